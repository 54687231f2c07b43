"""Image encoder shared by BC pre-training and RL (frozen there).

Architecture (DrQ/IBRL-style small conv net, sized for the 2-core CPU budget in DESIGN.md §4):
per camera, uint8 RGB resized to ``input_size``² → /255 → 4 conv layers (3×3, 32-64-64-64 channels,
strides 2-2-2-1, ReLU) → flatten → linear → LayerNorm → tanh. Cameras do not share weights (their
viewpoints differ); the output is the concatenation over cameras, ``feature_dim`` per camera.
"""
from __future__ import annotations

import os
import platform
from dataclasses import dataclass

import torch
import torch.nn.functional as F
from torch import nn

IS_X86_64 = platform.machine().lower() in ("x86_64", "amd64")
"""Whether this host is x86-64, the architecture the oneDNN ISA pin applies to."""
REPRODUCIBLE_ONEDNN_ISA = "AVX2"
"""oneDNN kernel set the convolutions run with on x86-64 unless DNNL_MAX_CPU_ISA says otherwise."""


def pin_onednn_isa() -> None:
    """Run the convolutions with the same oneDNN kernels on every x86-64 host.

    oneDNN picks its convolution kernels by the CPU's widest vector ISA, and its AVX2 and AVX-512 kernels sum in
    different orders, so one seed trains a different BC on each: pick_place's seed-1 launch BC ended at loss 0.324
    with AVX2 and 0.363 with AVX-512 and solved 19 against 16 of the 20 evaluation scenes; dex_grasp's seed-0 BC 15
    against 16 (docs/results.md, thirty-second round). Pinning one kernel set makes a seed mean the same numbers on
    every host, and AVX2 is the set every x86-64 host here has. Rounds that ran on an AVX-512 host (dex_grasp's
    sixteenth and seventeenth) repeat with DNNL_MAX_CPU_ISA=AVX512_CORE on one. oneDNN reads the variable at its
    first convolution, after this module loads; a user's own setting wins; other architectures are left alone.
    """
    if IS_X86_64:
        os.environ.setdefault("DNNL_MAX_CPU_ISA", REPRODUCIBLE_ONEDNN_ISA)


pin_onednn_isa()


@dataclass(frozen=True)
class EncoderConfig:
    """Shape of the image encoder."""

    num_cameras: int = 2
    """Number of cameras stacked in the input, in TaskSpec.cameras order."""
    input_size: int = 64
    """Square resolution the conv net runs at; frames are resized to it."""
    feature_dim: int = 128
    """Output features per camera."""
    channels: tuple[int, ...] = (32, 64, 64, 64)
    """Conv channels per layer."""


class CameraTrunk(nn.Module):
    """Conv trunk for one camera."""

    def __init__(self, cfg: EncoderConfig):
        super().__init__()
        layers: list[nn.Module] = []
        in_ch = 3
        for i, ch in enumerate(cfg.channels):
            layers += [nn.Conv2d(in_ch, ch, 3, stride=2 if i < 3 else 1, padding=1), nn.ReLU(inplace=True)]
            in_ch = ch
        self.conv = nn.Sequential(*layers)
        with torch.no_grad():
            n_flat = self.conv(torch.zeros(1, 3, cfg.input_size, cfg.input_size)).numel()
        self.proj = nn.Sequential(nn.Linear(n_flat, cfg.feature_dim), nn.LayerNorm(cfg.feature_dim), nn.Tanh())

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.proj(self.conv(x).flatten(1))


class ImageEncoder(nn.Module):
    """uint8 images [B, num_cameras, H, W, 3] (or float in [0,1], channels-first) → features [B, out_dim]."""

    def __init__(self, cfg: EncoderConfig = EncoderConfig()):
        super().__init__()
        self.cfg = cfg
        self.trunks = nn.ModuleList(CameraTrunk(cfg) for _ in range(cfg.num_cameras))

    @property
    def out_dim(self) -> int:
        return self.cfg.feature_dim * self.cfg.num_cameras

    def preprocess(self, images: torch.Tensor) -> torch.Tensor:
        """uint8 [B, C, H, W, 3] → float [B, C, 3, S, S] in [0, 1] at the encoder's resolution."""
        if images.dtype == torch.uint8:
            images = images.permute(0, 1, 4, 2, 3).float().div_(255.0)
        b, c, ch, h, w = images.shape
        if c != self.cfg.num_cameras or ch != 3:
            raise ValueError(f"expected [B, {self.cfg.num_cameras}, H, W, 3] images, got {list(images.shape)}")
        size = self.cfg.input_size
        if (h, w) != (size, size):
            images = F.interpolate(images.reshape(b * c, ch, h, w), size=(size, size), mode="bilinear",
                                   align_corners=False, antialias=True).reshape(b, c, ch, size, size)
        return images

    def forward(self, images: torch.Tensor, preprocessed: bool = False) -> torch.Tensor:
        x = images if preprocessed else self.preprocess(images)
        return torch.cat([trunk(x[:, i]) for i, trunk in enumerate(self.trunks)], dim=1)
