"""Which part of an RL agent makes it succeed where its BC policy alone does not (pick_insert sixth round).

    MUJOCO_GL=egl .venv/bin/python docs/results/probes/gripper_source.py runs/experiments/reduced_cpu_insert/main/pick_insert/ibrl/seed0
    MUJOCO_GL=egl .venv/bin/python docs/results/probes/gripper_source.py SIMLAUNCHER_RUN 20 IBRL_RUN

Loads the run's latest checkpoint and runs 20 evaluation trials (the scenes and deterministic acting of the
run's own evaluation) with: (a) the agent as evaluated (proposal argmax, gripper critic); (b) the BC policy alone,
through the same observation path; (c) the BC's continuous action with the gripper critic's greedy command.
"""
import sys

import numpy as np

from simlauncher.rl.evaluation import EVAL_SEED, run_trials
from simlauncher.rl.train_loop import load_checkpointed_run, obs_to_state


def main() -> None:
    run = load_checkpointed_run(sys.argv[1])
    env, trials = run.env_factory(EVAL_SEED), int(sys.argv[2]) if len(sys.argv) > 2 else 20
    ac = run.task.continuous_dim

    def bc_only(obs):
        return run.bc.act(obs_to_state(obs, run.ext)[None])[0]

    def bc_with_gripper_critic_of(agent):
        def act(obs):
            state = obs_to_state(obs, run.ext)
            a = np.array(run.bc.act(state[None])[0], np.float32)
            a[ac] = agent.act(state, deterministic=True)[ac]  # that agent's greedy gripper command
            return a
        return act

    variants = [("agent", run.eval_act), ("bc alone", bc_only), ("bc + gripper critic", bc_with_gripper_critic_of(run.agent))]
    if len(sys.argv) > 3:
        variants.append((f"bc + gripper critic of {sys.argv[3]}", bc_with_gripper_critic_of(load_checkpointed_run(sys.argv[3]).agent)))
    for name, act in variants:
        res = run_trials(env, act, trials)
        print(f"{name}: {res['successes']}/{trials} (mean length {res['mean_length']:.1f})", flush=True)


if __name__ == "__main__":
    main()
