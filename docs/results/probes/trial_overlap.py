"""Which evaluation trials a run's agent and its BC alone each solve (issue #9, thirty-ninth round), from the JSON
files of ``proposal_rule.py --margins M 100`` (margin 100: the BC's action always wins, so that row is the BC alone).

    python3 docs/results/probes/trial_overlap.py FILE.json [FILE.json ...] [--agent-margin 0.02] [--bc-margin 100]

Per run: each row's trials in scene order (1 = success), then how many trials only the agent solves, only the BC,
both, and the share of the agent's steps that executed the BC's action.
"""
from __future__ import annotations

import argparse
import json
from collections import defaultdict


def overlap(agent: list[int], bc: list[int]) -> dict[str, int]:
    """Counts of trials solved by the agent only, the BC only, and both (same scenes, same order)."""
    if len(agent) != len(bc):
        raise ValueError(f"the two rows have {len(agent)} and {len(bc)} trials; they must cover the same scenes")
    pairs = list(zip(agent, bc))
    return {"agent_only": sum(a and not b for a, b in pairs), "bc_only": sum(b and not a for a, b in pairs),
            "both": sum(a and b for a, b in pairs)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("files", nargs="+", help="proposal_rule.py --json outputs")
    ap.add_argument("--agent-margin", type=float, default=0.02, help="the margin of the agent's row")
    ap.add_argument("--bc-margin", type=float, default=100.0, help="the margin of the BC-alone row")
    args = ap.parse_args()
    rows = defaultdict(dict)
    for path in args.files:
        for r in json.load(open(path)):
            rows[r["run"]][float(r["margin"])] = r
    for run, by_margin in rows.items():
        if args.agent_margin not in by_margin or args.bc_margin not in by_margin:
            raise SystemExit(f"{run}: needs rows at margins {args.agent_margin} and {args.bc_margin}, "
                             f"has {sorted(by_margin)}; rerun proposal_rule.py with both")
        a, b = by_margin[args.agent_margin], by_margin[args.bc_margin]
        counts = overlap(a["per_trial"], b["per_trial"])
        print(f"{run}: agent {''.join(map(str, a['per_trial']))} ({a['successes']}), "
              f"BC alone {''.join(map(str, b['per_trial']))} ({b['successes']}); agent only {counts['agent_only']}, "
              f"BC only {counts['bc_only']}, both {counts['both']}; BC's action on {a['bc_share']:.0%} of the agent's steps")


if __name__ == "__main__":
    main()
