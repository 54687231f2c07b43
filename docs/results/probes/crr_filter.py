"""How selective a CRR actor's advantage filter is on a run's buffers (probe c1, docs/rl.md "Fifth round").

    MUJOCO_GL=egl .venv/bin/python docs/results/probes/crr_filter.py runs/probe5/c1_crr_after500

Loads the run's latest checkpoint and, on up to 2048 rows of each buffer (R, D_sim, D_real), prints the share of
rows the CRR filter keeps (Q(s, a_stored) > Q(s, a_π), ensemble mean), the spread of that advantage, the share
kept among rows of successful episodes (``mc_return`` > 0) vs. failed ones (truncated: no known return), and how
far the actor's mean action is from the BC action.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import torch

from actor_drift import buffer_samples  # same folder (the script's directory is on sys.path)
from simlauncher.rl.train_loop import load_checkpointed_run


@torch.no_grad()
def report(run, samples: int = 2048) -> None:
    agent = run.agent
    torch.manual_seed(0)
    for name, buf, idx, s, mu, a_bc, a in buffer_samples(run, samples):
        a_pi, _ = agent.actor(s)
        adv = (agent.critic(s, a).mean(0) - agent.critic(s, a_pi).mean(0)).numpy()
        line = (f"{name} ({len(buf)} rows): kept {np.mean(adv > 0):.0%}, advantage p10/p50/p90 "
                f"{np.percentile(adv, 10):+.4f} / {np.percentile(adv, 50):+.4f} / {np.percentile(adv, 90):+.4f}")
        mc = getattr(buf, "mc_return", None)
        if mc is not None:
            g = np.asarray(mc)[idx]
            ok, bad = g > 0, ~np.isfinite(g)  # success terminates; a failed episode is truncated (no known return)
            if ok.any() and bad.any():
                line += f"; kept in successful episodes {np.mean(adv[ok] > 0):.0%}, in failed {np.mean(adv[bad] > 0):.0%}"
        print(line)
        print("  |mu - a_bc| per dim:", np.round((mu - a_bc).abs().mean(0).numpy(), 3))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    report(load_checkpointed_run(Path(sys.argv[1])))
