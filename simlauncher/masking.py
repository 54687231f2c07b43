"""Background masking: the one function that turns (image, foreground mask) into the policy input.

SimLauncher masks the background in both simulation and the real world (paper §III-B) so that the
visuomotor policy sees only the task objects and the robot; pre-training (ground-truth segmentation)
and the mask tracker (tracked masks) call this same function, so train and deploy inputs match.
"""
from __future__ import annotations

import numpy as np


def apply_mask(image: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Zero every pixel of ``image`` (uint8[H,W,3]) where ``mask`` (uint8[H,W], 0 = background) is 0."""
    if image.dtype != np.uint8 or image.ndim != 3 or image.shape[2] != 3:
        raise ValueError(f"image must be uint8[H,W,3], got {image.dtype}{list(image.shape)}")
    if mask.dtype != np.uint8 or mask.shape != image.shape[:2]:
        raise ValueError(f"mask must be uint8{list(image.shape[:2])}, got {mask.dtype}{list(mask.shape)}")
    return np.where(mask[..., None] > 0, image, np.uint8(0))


def masked_images(obs: dict) -> dict[str, np.ndarray]:
    """An env observation's camera images, each masked with its mask when the observation carries one
    (``obs["masks"]``, the sim's ground truth); cameras without a mask pass unchanged."""
    masks = obs.get("masks") or {}
    return {c: apply_mask(img, masks[c]) if c in masks else img for c, img in obs["images"].items()}
