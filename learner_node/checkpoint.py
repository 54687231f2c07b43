"""Learner checkpoints: a directory of non-pickle record files, committed atomically.

Layout: ``agent.slrc`` (networks, optimisers, temperature), one ``.npz`` per buffer
(``allow_pickle=False``) and ``learner.json`` (counters, duplicate filter, weight version). The
directory is written as ``checkpoint.tmp`` and renamed over ``checkpoint``, so a crash leaves either the
old or the new checkpoint, never a mix.
"""
from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

from msgs_py.records import Kind, read_record_file, write_record_file


def save_checkpoint(root: Path, agent_arrays: dict, buffers: dict, state: dict) -> Path:
    root = Path(root)
    tmp, final, old = root / "checkpoint.tmp", root / "checkpoint", root / "checkpoint.old"
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    write_record_file(tmp / "agent.slrc", Kind.CHECKPOINT, agent_arrays, {"what": "agent"})
    for name, buf in buffers.items():
        buf.save(tmp / f"buffer_{name}.npz")
    with open(tmp / "learner.json", "w") as fh:
        json.dump(state, fh)
        fh.flush()
        os.fsync(fh.fileno())
    shutil.rmtree(old, ignore_errors=True)
    if final.exists():
        final.rename(old)
    tmp.rename(final)
    shutil.rmtree(old, ignore_errors=True)
    return final


def load_checkpoint(root: Path, buffer_cls) -> tuple[dict, dict, dict] | None:
    """(agent arrays, buffers by name, learner state) or None when no checkpoint exists."""
    final = _committed(root)
    if final is None:
        return None
    agent, state = _agent_and_state(final)
    buffers = {p.stem[len("buffer_"):]: buffer_cls.load(p) for p in sorted(final.glob("buffer_*.npz"))}
    return agent, buffers, state


def load_agent_checkpoint(root: Path) -> tuple[dict, dict]:
    """(agent arrays, learner state) of a learner run dir, without its buffers (evaluation, analysis).

    Raises ``FileNotFoundError`` saying what is missing when the run dir holds no checkpoint."""
    final = _committed(root)
    if final is None:
        raise FileNotFoundError(f"{root}: no learner checkpoint (no {Path(root) / 'checkpoint'}); pass the learner's "
                                "run_dir, where it writes one every checkpoint_every_s and at shutdown")
    return _agent_and_state(final)


def checkpoint_state(root: Path) -> dict | None:
    """``learner.json`` of the committed checkpoint under ``root`` (counters, config), or None when there is none."""
    final = _committed(root)
    if final is None or not (final / "learner.json").exists():
        return None
    return json.loads((final / "learner.json").read_text())


def _committed(root: Path) -> Path | None:
    final = Path(root) / "checkpoint"
    if final.exists():
        return final
    old = Path(root) / "checkpoint.old"  # crash between the two renames
    return old if old.exists() else None


def _agent_and_state(final: Path) -> tuple[dict, dict]:
    if not (final / "learner.json").exists():
        raise FileNotFoundError(f"checkpoint {final} is incomplete (no learner.json); delete it to start fresh")
    state = json.loads((final / "learner.json").read_text())
    return read_record_file(final / "agent.slrc", expect_kind=Kind.CHECKPOINT).tensors, state
