"""Where a run's gripper critic disagrees with its BC policy's gripper command, on the states of its buffers
(issue #9, twentieth round: pick_insert's SimLauncher agent at 0-10 % where its BC alone gets 85-90 %).

    .venv/bin/python docs/results/probes/gripper_agreement.py RUN_DIR [--margin 0.02]

Loads the run's latest checkpoint. For every state of D_sim, D_real and the online buffer: the gripper command the
stored transition took, the BC policy's command, and the gripper critic's greedy command (argmax of the ensemble
mean, as ``Agent.act_tensor``). One table per buffer: rows = the stored command, columns = (BC's, critic's)
commands, with the share of states where the critic's preference over the BC's command is larger than twice the
margin (the proposal averages the gripper critic's value with the continuous critics', so a gap of 2 × margin in
gripper Q alone is what hands the step to the RL action when the continuous actions agree).
"""
import argparse

import numpy as np
import torch

from simlauncher.nn.heads import gripper_index
from simlauncher.rl.train_loop import load_checkpointed_run

NAMES = ("close", "stay", "open")  # gripper class index 0 / 1 / 2 = command values -1 / 0 / +1 (task_spec.GRIPPER_VALUES)


@torch.no_grad()
def commands(run, states: np.ndarray, batch: int = 4096) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """[N, D] states → (BC's command index, critic's greedy index, mean-Q gap critic − BC) over the batch."""
    ac, bc_idx, crit_idx, gap = run.task.continuous_dim, [], [], []
    for i in range(0, len(states), batch):
        s = torch.as_tensor(states[i:i + batch], dtype=torch.float32)
        b = gripper_index(run.bc.act_tensor(s)[:, ac])
        q = run.agent.grip(s).mean(0)  # [B, 3]
        c = q.argmax(-1)
        bc_idx.append(b.numpy()); crit_idx.append(c.numpy())
        gap.append((q.gather(1, c[:, None]) - q.gather(1, b[:, None])).squeeze(1).numpy())
    return np.concatenate(bc_idx), np.concatenate(crit_idx), np.concatenate(gap)


def report(name: str, stored: np.ndarray, bc: np.ndarray, crit: np.ndarray, gap: np.ndarray, margin: float) -> None:
    print(f"\n{name}: {len(stored)} states; critic = BC on {100 * np.mean(bc == crit):.1f} %, "
          f"critic overrides (gap > {2 * margin:g}) on {100 * np.mean(gap > 2 * margin):.1f} %")
    print("stored | n | BC -> critic (share of the row, share of those with gap > 2·margin)")
    for k in range(3):
        rows = stored == k
        if not rows.any():
            continue
        cells = []
        for b in range(3):
            for c in range(3):
                m = rows & (bc == b) & (crit == c)
                if m.sum():
                    over = np.mean(gap[m] > 2 * margin)
                    cells.append(f"{NAMES[b]}->{NAMES[c]} {100 * m.sum() / rows.sum():.0f} % ({100 * over:.0f} %)")
        print(f"{NAMES[k]} | {rows.sum()} | " + ", ".join(cells))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="a `simlauncher train --out` directory with a checkpoint")
    ap.add_argument("--margin", type=float, default=0.02, help="the proposal margin the overrides are counted against")
    args = ap.parse_args()
    run = load_checkpointed_run(args.run)
    if run.bc is None or run.agent is None or run.agent.grip is None:
        raise SystemExit(f"{args.run}: needs a BC policy and an agent with a gripper critic")
    print(f"{args.run} at {run.env_step} env steps, {run.agent.num_updates} updates")
    for name, buf in run.buffers.items():
        if len(buf) == 0:
            continue
        tb = buf.get(np.arange(len(buf)))
        stored = gripper_index(torch.as_tensor(tb["action"][:, run.task.continuous_dim], dtype=torch.float32)).numpy()
        report(name, stored, *commands(run, tb["state"].astype(np.float32)), args.margin)


if __name__ == "__main__":
    main()
