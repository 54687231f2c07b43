"""Evaluation trials of trained agents under each proposal scoring rule (`proposal_q`, `proposal_margin`), issue #9
seventh and thirteenth rounds.

    MUJOCO_GL=egl .venv/bin/python docs/results/probes/proposal_rule.py RUN [RUN ...] [--rules min min_advantage]
        [--margins 0 0.02] [--trials 20] [--scene-base 12345] [--parts-from RUN [--parts actor critic grip]] [--json F]

Loads each run's latest checkpoint and runs its evaluation trials (deterministic acting, proposal argmax) once per
rule and margin, changing nothing but ``AgentConfig.proposal_q`` and ``proposal_margin`` — the weights are the
checkpoint's. ``--scene-base`` picks
the scenes (``simlauncher.rl.evaluation.eval_scene_seed``): 12345 are the runs' own evaluation scenes; another base
gives scenes no run was evaluated on. ``--parts-from`` puts the named parts of another run's agent (its latest
checkpoint's weights: the actor, the continuous critics, the gripper critic) in each run's agent, which keeps the rest:
with a frozen distilled actor the parts of two warm starts can be crossed (thirty-sixth round). Prints successes per
run and rule, and the share of evaluation steps that executed the BC's action (``bc_share``); the JSON also holds
each trial's success in scene order (``per_trial``).
"""
from __future__ import annotations

import argparse
import json
from collections import Counter
from dataclasses import replace

from simlauncher.rl.evaluation import run_trials
from simlauncher.rl.train_loop import load_checkpointed_run


def count_sources(proposal) -> Counter:
    """Count which action (``'rl'`` / ``'bc'``) each of ``proposal.propose``'s calls returns from now on."""
    counts, propose = Counter(), proposal.propose

    def counted(*args, **kwargs):
        result = propose(*args, **kwargs)
        counts[result.source] += 1
        return result

    proposal.propose = counted
    return counts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="training run directories (with latest.json)")
    ap.add_argument("--rules", nargs="+", default=["min", "min_advantage"], help="proposal_q values to compare")
    ap.add_argument("--margins", nargs="+", type=float, default=[0.0], help="proposal_margin values to compare")
    ap.add_argument("--trials", type=int, default=20, help="evaluation trials per run and rule")
    ap.add_argument("--scene-base", type=int, default=12345, help="base seed of the scenes (12345: the runs' own)")
    ap.add_argument("--parts-from", help="a run whose --parts replace each run's own")
    ap.add_argument("--parts", nargs="+", choices=["actor", "critic", "grip"], default=["actor"],
                    help="which of the agent's networks --parts-from gives (default: the actor)")
    ap.add_argument("--json", help="write the results to this file")
    args = ap.parse_args()
    rows = []
    donor = load_checkpointed_run(args.parts_from).agent.policy_arrays() if args.parts_from else {}
    swapped = {k: v for k, v in donor.items() if k.split(".")[0] in args.parts}
    if args.parts_from and not swapped:
        ap.error(f"{args.parts_from}'s agent has none of {args.parts} (a task without a gripper has no 'grip')")
    for path in args.runs:
        run = load_checkpointed_run(path)
        if swapped:
            run.agent.load_policy_arrays({**run.agent.policy_arrays(), **swapped})
        env = run.env_factory(args.scene_base)
        sources = count_sources(run.eval_proposal)
        for rule, margin in ((r, m) for r in args.rules for m in args.margins):
            run.agent.cfg = replace(run.agent.cfg, proposal_q=rule, proposal_margin=margin)
            sources.clear()
            res = run_trials(env, run.eval_act, args.trials, base=args.scene_base, per_trial=True)
            res["bc_share"] = round(sources["bc"] / max(sum(sources.values()), 1), 4)
            rows.append({"run": path, "env_step": run.env_step, "rule": rule, "margin": margin,
                         "scene_base": args.scene_base, **res,
                         **({"parts_from": args.parts_from, "parts": args.parts} if swapped else {})})
            print(f"{path} @ {run.env_step}: {rule}, margin {margin}: {res['successes']}/{args.trials} "
                  f"(mean length {res['mean_length']:.1f}, the BC's action on {res['bc_share']:.0%} of the steps)",
                  flush=True)
        if hasattr(env, "close"):
            env.close()
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
