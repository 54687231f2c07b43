"""Demo bags → episodes for a demo buffer (D_sim, D_real), read the same way by the learner node and the
in-process training loop.

D_real holds successful episodes only (paper §III: 20 successful real rollouts of the sim-pretrained policy, or
human demos for IBRL / RLPD), while a hybrid D_sim holds failures on purpose (Takeaway 3). A failed episode among
the D_real bags is almost always a path mistake — a collect run keeps its failures in ``bags_failed/`` beside
``bags/`` and a folder is searched recursively — so the caller that expects successes gets a warning naming it.
"""
from __future__ import annotations

from msgs_py.bag_io import Episode, find_bags, read_episode_bag
from simlauncher.task_spec import TaskSpec


def read_demo_episodes(patterns, task: TaskSpec, name: str, warn=None) -> list[Episode]:
    """The episodes of the bags under ``patterns`` (paths, folders or globs) for buffer ``D_name``; ``warn(msg)``
    is called when some of them failed (pass it where the buffer should hold successes only)."""
    episodes = [read_episode_bag(p, task) for p in find_bags(patterns)] if patterns else []
    failed = sum(not e.success for e in episodes)
    if failed and warn is not None:
        warn(f"D_{name} holds {failed} failed episodes of {len(episodes)}: D_{name} is meant to hold successes only "
             "(a collect run keeps its failures in bags_failed/ next to bags/; point the parameter at bags/)")
    return episodes
