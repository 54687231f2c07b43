"""The scripted expert (privileged state) on the evaluation scenes (issue #9 probe): per scene its object start,
success and episode length. Says whether a scene the policies fail is feasible at all in that profile.

    .venv/bin/python docs/results/probes/expert_scenes.py --task pick_insert --profile real --approach funnel_slot
"""
import argparse

import numpy as np

from sim_node.env import SimLauncherEnv
from sim_node.expert import ScriptedExpert, run_episode
from simlauncher.rl.evaluation import eval_scene_seed


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--task", default="pick_insert")
    ap.add_argument("--profile", default="real", help="sim profile name or YAML")
    ap.add_argument("--approach", default="funnel_slot", help="the expert's approach (sim_node.expert.APPROACHES)")
    ap.add_argument("--trials", type=int, default=20, help="evaluation scenes 0..N-1")
    args = ap.parse_args()
    env = SimLauncherEnv(args.task, profile=args.profile, render=False, seed=0)
    ok = 0
    for k in range(args.trials):
        seed = eval_scene_seed(k)
        expert = ScriptedExpert(args.task, rng=np.random.default_rng(seed), approach=args.approach)
        success, steps = run_episode(env, expert, seed=seed)
        start = env.scene_state().obj_init[:2]   # the start the episode's reset drew
        ok += success
        print(f"scene {seed}: object at ({start[0]:.3f}, {start[1]:.3f}) success {int(success)} steps {steps}")
    print(f"{ok} of {args.trials} scenes succeeded ({args.task}, {args.profile}, {args.approach})")


if __name__ == "__main__":
    main()
