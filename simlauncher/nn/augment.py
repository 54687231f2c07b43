"""Batched image augmentation for visuomotor BC pre-training (torch, CPU).

Two augmentations, as in DrQ (Kostrikov et al. 2020) and IBRL (Hu et al. 2023), which SimLauncher's BC
follows: a random shift (replicate-pad by ``pad`` pixels, then crop back at a random offset — the
"pad+crop" of DrQ with pad 4 at 84², scaled here to 64²) and colour jitter (brightness, contrast,
saturation) to widen the visual distribution the sim-trained policy sees before it meets the real
cameras.

Both work on the encoder's preprocessed layout, float ``[..., 3, H, W]`` in [0, 1], so they run after
``ImageEncoder.preprocess`` (i.e. at 64², the cheap resolution) and before ``encoder(x, preprocessed=True)``.
Pixels that are exactly 0 in all channels are the masked background (``simlauncher.masking``); colour
jitter keeps them at 0 because the real pipeline's masked frames have a black background too.
"""
from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F


@dataclass(frozen=True)
class AugmentConfig:
    """Strength of each augmentation; 0 disables it."""

    shift_pad: int = 4
    """Replicate-padding in pixels before the random crop (DrQ: 4 px at 84²)."""
    brightness: float = 0.2
    """Brightness factor drawn uniformly from [1 - b, 1 + b]."""
    contrast: float = 0.2
    """Contrast factor drawn uniformly from [1 - c, 1 + c] (around each image's foreground mean)."""
    saturation: float = 0.2
    """Saturation factor drawn uniformly from [1 - s, 1 + s] (blend with the grey image)."""
    keep_background: bool = True
    """Keep all-zero (masked background) pixels at 0 under colour jitter."""
    rotate_deg: float = 0.0
    """In-plane rotation drawn uniformly from ±deg per image (0: off). A camera's roll is the part of an extrinsic
    error a shift cannot imitate: 1.5° of roll on the side camera alone took the 1000-demo BC from 90 % to 20 %
    (docs/results.md, Table II "Which camera poses")."""


def _flat(x: torch.Tensor) -> tuple[torch.Tensor, tuple[int, ...]]:
    if x.ndim < 4 or x.shape[-3] != 3:
        raise ValueError(f"expected float images [..., 3, H, W], got {list(x.shape)}")
    if not x.is_floating_point():
        raise ValueError(f"expected float images in [0, 1], got dtype {x.dtype}; run ImageEncoder.preprocess first")
    return x.reshape(-1, *x.shape[-3:]), tuple(x.shape)


def random_shift(x: torch.Tensor, pad: int = 4, generator: torch.Generator | None = None) -> torch.Tensor:
    """Pad+crop: each image in ``[..., 3, H, W]`` shifted by an independent integer offset in [-pad, pad]."""
    if pad <= 0:
        return x
    flat, shape = _flat(x)
    n, _, h, w = flat.shape
    padded = F.pad(flat, (pad, pad, pad, pad), mode="replicate")
    oy = torch.randint(0, 2 * pad + 1, (n,), generator=generator)
    ox = torch.randint(0, 2 * pad + 1, (n,), generator=generator)
    rows = (torch.arange(h)[None, :] + oy[:, None])[:, :, None]  # [n, h, 1]
    cols = (torch.arange(w)[None, :] + ox[:, None])[:, None, :]  # [n, 1, w]
    out = padded[torch.arange(n)[:, None, None], :, rows, cols]  # [n, h, w, 3]
    return out.permute(0, 3, 1, 2).reshape(shape)


def random_rotate(x: torch.Tensor, max_deg: float, generator: torch.Generator | None = None) -> torch.Tensor:
    """Each image in ``[..., 3, H, W]`` rotated about its centre by an independent angle in [-max_deg, max_deg]
    (bilinear; pixels rotated in from outside the frame are 0, the masked background's value)."""
    if max_deg <= 0:
        return x
    flat, shape = _flat(x)
    n = flat.shape[0]
    theta = (torch.rand(n, generator=generator) * 2.0 - 1.0) * (max_deg * torch.pi / 180.0)
    cos, sin, zero = torch.cos(theta), torch.sin(theta), torch.zeros(n)
    affine = torch.stack([torch.stack([cos, -sin, zero], 1), torch.stack([sin, cos, zero], 1)], 1).to(flat.dtype)
    grid = F.affine_grid(affine, list(flat.shape), align_corners=False)
    out = F.grid_sample(flat, grid, mode="bilinear", padding_mode="zeros", align_corners=False)
    return out.clamp(0.0, 1.0).reshape(shape)


def _uniform(n: int, strength: float, generator: torch.Generator | None) -> torch.Tensor:
    return 1.0 + (torch.rand(n, 1, 1, 1, generator=generator) * 2.0 - 1.0) * strength


def color_jitter(x: torch.Tensor, brightness: float = 0.2, contrast: float = 0.2, saturation: float = 0.2,
                 keep_background: bool = True, generator: torch.Generator | None = None) -> torch.Tensor:
    """Per-image random brightness, contrast and saturation; output clamped to [0, 1]."""
    flat, shape = _flat(x)
    n = flat.shape[0]
    background = (flat == 0).all(dim=1, keepdim=True) if keep_background else None
    out = flat
    if brightness > 0:
        out = out * _uniform(n, brightness, generator)
    if contrast > 0:
        # Mean over foreground pixels only, so a mostly-black masked frame keeps its object contrast.
        fg = (~background).float() if background is not None else torch.ones_like(out[:, :1])
        mean = (out.mean(dim=1, keepdim=True) * fg).sum(dim=(2, 3), keepdim=True) / fg.sum(dim=(2, 3), keepdim=True).clamp_min(1.0)
        out = (out - mean) * _uniform(n, contrast, generator) + mean
    if saturation > 0:
        grey = (0.299 * out[:, 0:1] + 0.587 * out[:, 1:2] + 0.114 * out[:, 2:3])  # ITU-R BT.601 luma
        out = (out - grey) * _uniform(n, saturation, generator) + grey
    out = out.clamp(0.0, 1.0)
    if background is not None:
        out = out.masked_fill(background, 0.0)
    return out.reshape(shape)


class Augmenter:
    """Applies the configured augmentations to a preprocessed batch ``[B, C, 3, H, W]`` (float, [0, 1])."""

    def __init__(self, cfg: AugmentConfig = AugmentConfig(), seed: int | None = None):
        self.cfg = cfg
        self.generator = torch.Generator().manual_seed(seed) if seed is not None else None

    def __call__(self, x: torch.Tensor) -> torch.Tensor:
        c = self.cfg
        x = random_rotate(x, c.rotate_deg, self.generator)
        x = random_shift(x, c.shift_pad, self.generator)
        if c.brightness > 0 or c.contrast > 0 or c.saturation > 0:
            x = color_jitter(x, c.brightness, c.contrast, c.saturation, c.keep_background, self.generator)
        return x
