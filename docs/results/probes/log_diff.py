"""First update where two state-policy runs' training logs differ (the runs are deterministic: docs/results.md,
"Rerun with the current code").

    python3 docs/results/probes/log_diff.py runs/pre3/pp_state_8cf2c15/log.jsonl runs/pre3/pp_state_fixed_2ms/log.jsonl ...

Compares every field of each `log.jsonl` line except wall-clock ones (time, env_steps_per_s, wall_s) with the
first file's; prints, per other file, its line count and the first differing step with up to three fields.
"""
import json
import sys

CLOCK_FIELDS = ("time", "env_steps_per_s", "wall_s")


def _load(path: str) -> list[dict]:
    with open(path) as f:
        return [{k: v for k, v in json.loads(line).items() if k not in CLOCK_FIELDS} for line in f]


def first_difference(ref: list[dict], other: list[dict]):
    for a, b in zip(ref, other):
        if a != b:
            return a["step"], {k: (a.get(k), b.get(k)) for k in a if a.get(k) != b.get(k)}
    return None, {}


if __name__ == "__main__":
    reference = _load(sys.argv[1])
    for path in sys.argv[2:]:
        lines = _load(path)
        step, fields = first_difference(reference, lines)
        print(path, "lines", len(lines), "first diff at", step, list(fields.items())[:3] if step else "")
