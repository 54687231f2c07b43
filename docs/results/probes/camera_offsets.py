"""Which camera offsets break a BC policy? Evaluate it under camera-only profiles derived from the `real` offsets.

    .venv/bin/python docs/results/probes/camera_offsets.py runs/t2/bc_sim1000_cam2 OUT_DIR [N_RANDOM]

Variants of docs/results/table2/gap_profiles/real_cameras.yaml (everything else `twin`): the real offsets, front
camera only, side camera only (and its position, its rotation and
each rotation axis apart), the offsets negated, and N_RANDOM (default 4) fixed offsets drawn uniformly inside
±2 cm / ±2° (the cam2 rendering's jitter range; seed 0). 20 evaluation episodes each (seeds 12345*1000003+k, as
every Table II evaluation). Prints one line per variant and writes OUT_DIR/summary.json.
"""
import copy
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import yaml

BASE = Path("docs/results/table2/gap_profiles/real_cameras.yaml")


def variants(n_random: int) -> dict:
    base = yaml.safe_load(BASE.read_text())
    offs = base["camera_offsets"]
    out = {"real_offsets": offs,
           "front_only": {"front": offs["front"]},
           "side_only": {"side": offs["side"]},
           "side_pos_only": {"side": {"pos": offs["side"]["pos"], "euler_deg": [0.0, 0.0, 0.0]}},
           "side_rot_only": {"side": {"pos": [0.0, 0.0, 0.0], "euler_deg": offs["side"]["euler_deg"]}},
           **{f"side_rot_{ax}": {"side": {"pos": [0.0, 0.0, 0.0],
                                          "euler_deg": [v if i == k else 0.0 for i, v in enumerate(offs["side"]["euler_deg"])]}}
              for k, ax in enumerate("xyz")},
           "negated": {c: {k: [-x for x in v] for k, v in o.items()} for c, o in offs.items()}}
    rng = np.random.default_rng(0)
    for i in range(n_random):
        out[f"random{i}"] = {c: {"pos": rng.uniform(-0.02, 0.02, 3).round(4).tolist(),
                                 "euler_deg": rng.uniform(-2, 2, 3).round(2).tolist()} for c in offs}
    return {name: {**copy.deepcopy(base), "name": f"cam_{name}", "camera_offsets": o} for name, o in out.items()}


def main(policy: str, out_dir: str, n_random: int = 4) -> None:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    summary = {}
    for name, prof in variants(n_random).items():
        path = out / f"cam_{name}.yaml"
        path.write_text(yaml.safe_dump(prof, sort_keys=False))
        res = out / f"cam_{name}.json"
        if not res.exists():
            subprocess.run([sys.executable, "-m", "simlauncher.cli", "pretrain", "eval", "--policy", policy,
                            "--task", "pick_place", "--profile", str(path), "--episodes", "20", "--image-size", "64",
                            "--out", str(res)], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        r = json.loads(res.read_text())
        summary[name] = {"success_rate": r["success_rate"], "offsets": prof["camera_offsets"]}
        print(f"{name:14s} {r['success_rate']:.2f}  {json.dumps(prof['camera_offsets'])}", flush=True)
    (out / "summary.json").write_text(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 4)
