"""What the gripper labels of a set of pick_insert state bags say, and where (thirtieth round, DAgger).

    python docs/results/probes/dagger_labels.py runs/exp/pick_insert/dagger2_states [--profile P] [--json F]

For every stored step: the gripper label (-1 close, 0 stay, +1 open), whether the toast is held then
(``logic.grasped``) and the TCP's distance to the grasp point; per episode, the distance at the last state before
the fingers start to close (the width drops) — where the driver's close began. Replays the stored simulator states
(set_state), so it reads the bags as `pretrain render` does; no policy runs.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bags", help="a folder of pick_insert state bags (pretrain collect / dagger output)")
    ap.add_argument("--profile", default="docs/results/probes/insert_slot/profiles/twin_latency1.yaml",
                    help="the profile the bags were recorded in (its state layout)")
    ap.add_argument("--json", default="", help="write the summary here")
    a = ap.parse_args()
    from sim_node.env import SimLauncherEnv
    from simlauncher.pretrain.episodes import SimEpisode

    env = SimLauncherEnv("pick_insert", profile=a.profile, render=False, seed=0)
    rows, close_start = [], []
    paths = sorted(p for p in Path(a.bags).glob("ep_*") if (p / "metadata.yaml").is_file())
    for path in paths:
        ep = SimEpisode.load(path, "pick_insert")
        env.reset(seed=int(ep.meta["seed"]))
        dist, width, held = [], [], []
        for state in ep.sim_states:
            env.set_state(state)
            s = env.scene_state()
            dist.append(float(np.linalg.norm(s.tcp - env.logic.grasp_point(s))))  # the expert's grasp point
            width.append(float(s.grip[0]))
            held.append(bool(env.logic.grasped(s)))
        rows += [(float(ep.actions[t, -1]), held[t], dist[t]) for t in range(len(ep))]
        closing = np.flatnonzero(np.diff(width) < -1e-3)
        if closing.size:
            close_start.append(dist[int(closing[0])])
    r = np.array(rows, float)
    cells = {}
    for label in (-1, 0, 1):
        for held in (0, 1):
            m = (r[:, 0] == label) & (r[:, 1] == held)
            cells[f"label {label:+d}, {'held' if held else 'not held'}"] = {
                "steps": int(m.sum()), "distance_median_m": round(float(np.median(r[m, 2])), 4) if m.any() else None}
    summary = {"bags": a.bags, "episodes": len(paths), "steps": int(len(r)), "cells": cells,
               "close_start_distance_m": {"episodes": len(close_start),
                                          "median": round(float(np.median(close_start)), 4),
                                          "p10": round(float(np.percentile(close_start, 10)), 4),
                                          "p90": round(float(np.percentile(close_start, 90)), 4)}}
    print(json.dumps(summary, indent=1))
    if a.json:
        Path(a.json).write_text(json.dumps(summary, indent=1) + "\n")


if __name__ == "__main__":
    main()
