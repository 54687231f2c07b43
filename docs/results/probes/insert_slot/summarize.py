"""One table row per insert_phases.py JSON of this directory (nineteenth round, issue 9).

    .venv/bin/python docs/results/probes/insert_slot/summarize.py [JSON ...]   (default: every phases_*.json here)
"""
import json
import sys
from pathlib import Path

paths = [Path(p) for p in sys.argv[1:]] or sorted(Path(__file__).parent.glob("phases_*.json"))
print("| file | success | stage 0 / 1 / 2 / 3 | grasp offset x / y (cm) | xy error at lowest x / y (cm) | mean length |")
print("|---|---|---|---|---|---|")
for p in paths:
    d = json.loads(p.read_text())
    s, eps = d["summary"], d["episodes"]
    st = " / ".join(str(s["max_stage_counts"][str(k)]) for k in range(4))
    off = s["grasp_offset_mean"]; low = s["xy_err_at_lowest_abs_mean"]
    cm = lambda v: " / ".join(f"{100 * x:.2f}" for x in v[:2]) if v else "—"  # noqa: E731
    length = sum(e["steps"] for e in eps) / len(eps)
    print(f"| {p.stem} | {round(100 * s['success_rate'])} % | {st} | {cm(off)} | {cm(low)} | {length:.1f} |")
