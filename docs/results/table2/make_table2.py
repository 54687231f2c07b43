"""Collect the Table II analog results (runs/t2 by default) into docs/results/table2: eval JSONs, table2.csv,
collect/render JSONs, table2.png.  Run from the repository root after run_table2.sh:
    .venv/bin/python docs/results/table2/make_table2.py [T]"""
import csv, json, re, shutil, sys
from pathlib import Path

T = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/t2")
OUT = Path("docs/results/table2")
BATCH = 32


def final_json(log: Path) -> dict:
    if not log.exists():
        return {}
    text = log.read_text(errors="replace")
    i = text.rfind("\n{")
    try:
        return json.loads(text[i + 1:]) if i >= 0 else {}
    except json.JSONDecodeError:
        return {}


walls = {}
for lg in ("driver.log", "followup.log"):  # END lines of run_table2.sh (first run, then the extension run)
    if (T / lg).exists():
        walls.update({m.group(1): int(m.group(2)) for m in re.finditer(r"^END\s+(\S+) \S+ wall_s=(\d+)", (T / lg).read_text(), re.M)})

specs = []  # (tag, label, demos, source, seed)
for s in (0, 1, 2):
    suf = "" if s == 0 else f"_seed{s}"
    specs += [(f"sim{n}{suf}", f"{n} sim demos", n, "sim", s) for n in (10, 20, 50, 100)]
    specs.append((f"human20{suf}", "20 stand-in human demos (real)", 20, "human", s))
specs += [("sim1000_s1500", "1000 sim demos, checkpoint 1500 of the run (export_ckpt.py)", 1000, "sim", 0),
          ("sim1000_s4500", "1000 sim demos", 1000, "sim", 0), ("sim1000_s15000", "1000 sim demos", 1000, "sim", 0),
          ("shipped", "shipped export artifacts/pick_place/bc_policy.rec (100 sim demos)", 100, "shipped", 0),
          ("headbc_human20", "IBRL human-BC: BCHead on frozen sim encoder, 20 human demos", 20, "headbc", 0)]
rows = []
for tag, label, n, source, seed in specs:
    row = {"row": tag, "label": label, "demos": n, "source": source, "bc_seed": seed}
    bc = final_json(T / f"bc_{tag}.log")
    if not bc and tag == "sim1000_s1500":  # an exported intermediate checkpoint of bc_sim1000: no log of its own
        full = final_json(T / "bc_sim1000_s4500.log")
        row.update({"pairs": full.get("pairs"), "steps": 1500, "batch": BATCH,
                    "epochs": round(1500 * BATCH / full["pairs"], 1) if full else None})
    if bc:
        row.update({"pairs": bc["pairs"], "steps": bc["steps"], "batch": BATCH,
                    "epochs": round(bc["steps"] * BATCH / bc["pairs"], 1), "final_mse": round(bc["mse"], 4),
                    "final_gripper_acc": round(bc["gripper_acc"], 3), "bc_steps_per_s": round(bc["steps_per_s"], 2),
                    "bc_wall_s": walls.get(f"bc_{tag}")})
    for prof in ("twin", "real"):
        f = T / "eval" / f"{tag}_{prof}.json"
        if f.exists():
            ev = json.loads(f.read_text())
            row[f"{prof}_success"] = ev["success_rate"]
            row[f"{prof}_n"] = f"{ev['successes']}/{ev['episodes']}"
            row[f"{prof}_mean_len"] = ev["mean_length"]
            row[f"{prof}_wall_s"] = round(ev["wall_s"], 1)
            shutil.copy(f, OUT / f.name)
    if len(row) > 5:
        rows.append(row)

keys = list(dict.fromkeys(k for r in rows for k in r))
with open(OUT / "table2.csv", "w", newline="") as fh:
    w = csv.DictWriter(fh, keys)
    w.writeheader()
    w.writerows(rows)
for name in ("collect_sim1000", "render_sim1000"):
    r = final_json(T / f"{name}.log")
    if r:
        r["wall_s"] = walls.get(name)
        if "frames" in r and r["wall_s"]:
            r["frames_per_s"] = round(r["frames"] / r["wall_s"], 1)
        (OUT / f"{name}.json").write_text(json.dumps(r, indent=2) + "\n")
        print(name, r)
for r in rows:
    print(r)

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

fig, ax = plt.subplots(figsize=(7, 4.5))
col = {"twin": "tab:blue", "real": "tab:red"}
for prof in ("twin", "real"):
    k = f"{prof}_success"
    sim = [r for r in rows if r["source"] == "sim" and k in r]
    line = {}  # demos -> successes of the seeds (1000: the longest-trained run)
    for n in sorted({r["demos"] for r in sim}):
        rs = [r for r in sim if r["demos"] == n]
        if n == 1000:
            rs = [max(rs, key=lambda r: r["steps"])]
        line[n] = [100 * r[k] for r in rs]
        ax.scatter([n] * len(rs), line[n], color=col[prof], s=12, alpha=0.5)
    ax.plot(list(line), [np.mean(v) for v in line.values()], "o-", color=col[prof],
            label=f"sim-demo BC, eval {prof} (mean of BC seeds; dots: seeds)")
    longest = max((r["steps"] for r in sim if r["demos"] == 1000), default=0)
    for r in sim:
        if r["demos"] == 1000 and r["steps"] < longest:
            ax.plot([r["demos"] * 0.93], [100 * r[k]], "x", color=col[prof], ms=8, label=f"1000 sim demos, {r['steps']} steps, eval {prof}")
    hum = [100 * r[k] for r in rows if r["source"] == "human" and k in r]
    if hum:
        ax.plot([20 * 1.08] * len(hum), hum, "*", color=col[prof], ms=13, mec="k", ls="none",
                label=f"20 stand-in human demos (real), end-to-end BC, eval {prof}")
    hb = [100 * r[k] for r in rows if r["source"] == "headbc" and k in r]
    if hb:
        ax.plot([20 * 1.16], hb, "D", color=col[prof], ms=7, mec="k", ls="none",
                label=f"20 human demos, head on frozen sim encoder (IBRL), eval {prof}")
ax.set_xscale("log")
ax.set_xticks([10, 20, 50, 100, 1000])
ax.set_xticklabels(["10", "20", "50", "100", "1000"])
ax.set_ylim(-5, 105)
ax.set_xlabel("demos")
ax.set_ylabel("success over 20 seeded episodes (%)")
ax.set_title("Table II analog: pick_place visuomotor BC (1500 steps × 32 up to 100 demos)", fontsize=9)
ax.grid(alpha=0.3)
ax.legend(fontsize=6, loc="upper left")
fig.tight_layout()
fig.savefig(OUT / "table2.png", dpi=120)
