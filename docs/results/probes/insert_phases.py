"""Where a pick_insert policy fails: per-episode stage reached, grasp offset and slot error (issue #4 probe).

    python docs/results/probes/insert_phases.py --policy runs/exp/pick_insert/bc_sim/bc_policy.rec --episodes 20 --image-size 64
    python docs/results/probes/insert_phases.py --expert --episodes 20 [--approach funnel] [--profile real]

Runs seeded episodes (the held-out evaluation scenes of simlauncher.rl.evaluation) of a BC export (masked
images, as `pretrain eval` feeds them) or of the scripted expert, and records from the simulator's privileged
state: the highest reward stage reached (0 reach/close, 1 lift, 2 carry over the slot, 3 lower into it), the
toast's offset in the gripper when first grasped (y is the slot's narrow axis: 7.5 mm clearance per side), its
yaw, the xy error to the slot at the lowest point after the carry, and for BC the action error against what the scripted expert
would command from the same state, per stage. Writes one JSON with the episodes and a summary.
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np


def _yaw_deg(q) -> float:
    w, x, y, z = q
    return math.degrees(math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))


def run_episode(env, act, expert, seed: int) -> dict:
    obs, _ = env.reset(seed=seed)
    expert.reset()
    goal = env.logic.goal()
    rec = {"seed": seed, "max_stage": 0, "grasp_step": None, "grasp_offset": None, "grasp_yaw_deg": None,
           "min_bottom_z": 1.0, "xy_err_at_lowest": None, "action_err_by_stage": {}}
    errs: dict[int, list] = {}
    done, info = False, {}
    while not done:
        s = env.scene_state()
        a_exp = np.asarray(expert.act(env), np.float32)
        a = a_exp if act is None else np.asarray(act(obs), np.float32)
        stage = int(env.logic.stage(s)[0])
        errs.setdefault(stage, []).append(np.abs(a - a_exp))
        obs, _, term, trunc, info = env.step(a)
        done = term or trunc
        s = env.scene_state()
        rec["max_stage"] = max(rec["max_stage"], int(info["stage"]))
        if info["grasped"] and rec["grasp_step"] is None:
            rec["grasp_step"] = int(info["episode_step"])
            rec["grasp_offset"] = [round(float(v), 4) for v in (s.obj_pos - s.tcp)]
            rec["grasp_yaw_deg"] = round(_yaw_deg(s.obj_quat), 1)
        bottom = float(s.obj_pos[2])
        if bottom < rec["min_bottom_z"] and rec["max_stage"] >= 2:  # lowest point once carried over the toaster
            rec["min_bottom_z"] = bottom
            rec["xy_err_at_lowest"] = [round(float(v), 4) for v in (s.obj_pos[:2] - goal[:2])]
    rec["success"] = bool(info.get("success", False))
    rec["steps"] = int(info.get("episode_step", 0))
    rec["action_err_by_stage"] = {str(k): [round(float(x), 3) for x in np.mean(v, axis=0)] for k, v in errs.items()}
    return rec


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--policy", default="", help="BC export (bc_policy.rec)")
    p.add_argument("--expert", action="store_true", help="roll out the scripted expert instead")
    p.add_argument("--approach", default="phased", help="the rolled-out expert's approach (sim_node.expert.APPROACHES); "
                   "the reference expert for the action errors of a BC stays 'phased'")
    p.add_argument("--profile", default="twin")
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--image-size", type=int, default=128, help="render size: the one the BC was trained on (its frames)")
    p.add_argument("--out", default="", help="JSON path (default: print the summary only)")
    a = p.parse_args()
    import torch

    torch.set_num_threads(1)
    from sim_node.env import SimLauncherEnv
    from sim_node.expert import ScriptedExpert
    from simlauncher.pretrain.evaluate import EvalConfig, eval_actor
    from simlauncher.rl.evaluation import eval_scene_seed

    act = None if a.expert else eval_actor(EvalConfig(policy=a.policy, task="pick_insert"))
    env = SimLauncherEnv("pick_insert", profile=a.profile, image_size=a.image_size, render=not a.expert, seed=12345)
    expert = ScriptedExpert("pick_insert", approach=a.approach if a.expert else "phased")
    eps = [run_episode(env, act, expert, eval_scene_seed(k, 12345)) for k in range(a.episodes)]
    grasped = [e for e in eps if e["grasp_offset"] is not None]
    summary = {
        "policy": "expert" if a.expert else a.policy, "profile": a.profile, "episodes": len(eps),
        "success_rate": float(np.mean([e["success"] for e in eps])),
        "max_stage_counts": {str(k): sum(e["max_stage"] == k for e in eps) for k in range(4)},
        "grasped": len(grasped),
        "grasp_offset_mean": np.mean([e["grasp_offset"] for e in grasped], axis=0).round(4).tolist() if grasped else None,
        "grasp_offset_std": np.std([e["grasp_offset"] for e in grasped], axis=0).round(4).tolist() if grasped else None,
        "grasp_yaw_abs_mean_deg": float(np.mean([abs(e["grasp_yaw_deg"]) for e in grasped])) if grasped else None,
        "xy_err_at_lowest_abs_mean": (np.mean([np.abs(e["xy_err_at_lowest"]) for e in grasped if e["xy_err_at_lowest"]],
                                              axis=0).round(4).tolist() if grasped else None),
    }
    print(json.dumps(summary, indent=1))
    if a.out:
        Path(a.out).parent.mkdir(parents=True, exist_ok=True)
        Path(a.out).write_text(json.dumps({"summary": summary, "episodes": eps}, indent=1) + "\n")


if __name__ == "__main__":
    main()
