"""The 66-d grasp vector: pack/unpack, per-dimension normalisation, finger thresholding.

Layout (``t2g_core.domain.schema.SLICES``): pose 48 (axis-angle, global 3 then
15 joints x 3) | betas 10 | transl 3 (metres) | fingers 5 (thumb .. little).
"""
from __future__ import annotations

import numpy as np
import torch
from torch import nn

from t2g_core.domain.schema import GRASP_DIM, SLICES

FINGER_THRESHOLD = 0.5
Array = np.ndarray | torch.Tensor  # the codec works on either, and returns the kind it is given


def pack(pose: Array, betas: Array, transl: Array, fingers: Array) -> Array:
    """Concatenate the parts, (..., 48), (..., 10), (..., 3), (..., 5) -> (..., 66).

    numpy arrays in give a numpy array; tensors give a tensor.
    """
    parts = (pose, betas, transl, fingers)
    if isinstance(pose, torch.Tensor):
        return torch.cat([torch.as_tensor(p, dtype=pose.dtype, device=pose.device) for p in parts], dim=-1)
    return np.concatenate([np.asarray(p) for p in parts], axis=-1)


def unpack(vec: Array) -> dict[str, Array]:
    """Views of a (..., 66) array or tensor: ``pose``, ``betas``, ``transl``, ``fingers``."""
    if vec.shape[-1] != GRASP_DIM:
        raise ValueError(f"grasp vectors must have {GRASP_DIM} numbers in the last dim, got shape {tuple(vec.shape)}")
    return {name: vec[..., s] for name, s in SLICES.items()}


def binarize_fingers(vec: Array, threshold: float = FINGER_THRESHOLD) -> Array:
    """A copy of (..., 66) grasp vectors with the finger-use dims set to 1 where > threshold, else 0."""
    out = vec.clone() if isinstance(vec, torch.Tensor) else np.array(vec, copy=True)
    f = out[..., SLICES["fingers"]]
    out[..., SLICES["fingers"]] = (f > threshold) * 1.0
    return out


class GraspNormalizer(nn.Module):
    """Per-dimension standardisation of grasp vectors; mean/std live in buffers (so in checkpoints).

    mean, std: (66,). std has a floor so constant dims (e.g. betas of a
    fixed-shape dataset) stay finite: they normalise to 0 and decode to the mean.
    """

    STD_FLOOR = 1e-3

    def __init__(self, mean: torch.Tensor | None = None, std: torch.Tensor | None = None):
        super().__init__()
        mean = torch.zeros(GRASP_DIM) if mean is None else mean
        std = torch.ones(GRASP_DIM) if std is None else std
        self.register_buffer("mean", torch.as_tensor(mean, dtype=torch.float32))
        self.register_buffer("std", torch.as_tensor(std, dtype=torch.float32))

    @classmethod
    def fit(cls, vectors: np.ndarray | torch.Tensor) -> "GraspNormalizer":
        """Statistics of (G, 66) grasp vectors."""
        v = torch.as_tensor(np.asarray(vectors), dtype=torch.float64)
        if v.ndim != 2 or v.shape[1] != GRASP_DIM or v.shape[0] < 2:
            raise ValueError(f"need at least 2 grasp vectors of shape (G, {GRASP_DIM}), got {tuple(v.shape)}")
        return cls(v.mean(0).float(), v.std(0).clamp_min(cls.STD_FLOOR).float())

    def normalize(self, vec: torch.Tensor) -> torch.Tensor:
        """(..., 66) grasp vectors -> zero-mean, unit-std coordinates."""
        return (vec - self.mean) / self.std

    def denormalize(self, vec: torch.Tensor) -> torch.Tensor:
        """Inverse of ``normalize``."""
        return vec * self.std + self.mean
