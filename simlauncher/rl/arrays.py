"""Flat ``dict[str, np.ndarray]`` views of modules and optimisers, and atomic pickle-free ``.npz`` files.

Weights and checkpoints travel as plain named arrays (records over DDS, ``.npz`` on disk) because
pickle executes code on load; ``np.load(..., allow_pickle=False)`` refuses object arrays.
"""
from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np
import torch
from torch import nn

META_KEY = "__meta_json__"


def module_arrays(prefix: str, module: nn.Module) -> dict[str, np.ndarray]:
    """Every parameter and buffer of ``module`` as ``{prefix + name: array}`` (copies)."""
    return {f"{prefix}{k}": v.detach().cpu().numpy().copy() for k, v in module.state_dict().items()}


def load_module_arrays(prefix: str, module: nn.Module, arrays: dict[str, np.ndarray]) -> None:
    """Inverse of ``module_arrays``; missing keys or wrong shapes raise naming the key."""
    state = module.state_dict()
    new = {}
    for k, ref in state.items():
        key = prefix + k
        if key not in arrays:
            raise KeyError(f"arrays lack {key!r} (have {len(arrays)} keys); was it saved by another network shape?")
        arr = np.asarray(arrays[key])
        if tuple(arr.shape) != tuple(ref.shape):
            raise ValueError(f"{key!r}: shape {list(arr.shape)} does not match the network's {list(ref.shape)}")
        new[k] = torch.as_tensor(arr, dtype=ref.dtype).clone()
    module.load_state_dict(new)


def optimizer_arrays(prefix: str, opt: torch.optim.Optimizer) -> dict[str, np.ndarray]:
    """Per-parameter optimiser state (Adam moments, step) as flat arrays; hyper-parameters come from config."""
    out = {}
    for idx, st in opt.state_dict()["state"].items():
        for k, v in st.items():
            out[f"{prefix}{idx}.{k}"] = torch.as_tensor(v).detach().cpu().numpy().copy()
    return out


def load_optimizer_arrays(prefix: str, opt: torch.optim.Optimizer, arrays: dict[str, np.ndarray]) -> None:
    sd = opt.state_dict()
    state: dict[int, dict[str, torch.Tensor]] = {}
    for key, arr in arrays.items():
        if not key.startswith(prefix):
            continue
        idx, name = key[len(prefix):].split(".", 1)
        value = np.asarray(arr).reshape(()) if name == "step" else np.asarray(arr)  # records store 0-d as [1]
        state.setdefault(int(idx), {})[name] = torch.as_tensor(value).clone()
    sd["state"] = state
    opt.load_state_dict(sd)


def save_npz_atomic(path: str | os.PathLike, arrays: dict[str, np.ndarray], meta: dict | None = None) -> Path:
    """Write ``arrays`` (+ JSON ``meta``) to ``path`` atomically: temp file in the same dir, then rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    payload = dict(arrays)
    for k, v in payload.items():
        if np.asarray(v).dtype == object:
            raise TypeError(f"array {k!r} has dtype object; only plain numeric arrays are saved (no pickle)")
    payload[META_KEY] = np.frombuffer(json.dumps(meta or {}).encode(), dtype=np.uint8)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            np.savez(f, **payload)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def load_npz(path: str | os.PathLike) -> tuple[dict[str, np.ndarray], dict]:
    """Read a file written by ``save_npz_atomic`` → (arrays, meta); never unpickles."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no such file {str(path)!r}")
    with np.load(path, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    meta_raw = arrays.pop(META_KEY, None)
    meta = json.loads(meta_raw.tobytes().decode()) if meta_raw is not None else {}
    return arrays, meta
