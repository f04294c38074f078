"""A canonical frame for centred clouds: principal axes with signs fixed by the third moment.

Clouds arrive in any orientation (camera frames). A network that is not
rotation invariant (PointNet++) then has to learn every object in all of
SO(3); in the cloud's principal-axis frame it sees a few canonical poses
instead. TextSegNet's per-point labels need nothing turned back; the grasp
models turn their grasps back into the input frame (``rotate_grasps``).
Models record whether they use it (``canonical_frame`` in their config; a
config without the field does not).
"""
from __future__ import annotations

import numpy as np
import torch


def principal_axes(points: torch.Tensor) -> torch.Tensor:
    """(B, 3, 3) orthonormal frames of centred clouds (B, N, 3): columns along decreasing variance,
    each signed so that the cloud's third moment along it is positive.

    ``points @ principal_axes(points)`` is then the same for any rotation of a cloud, except
    where the shape leaves axes undetermined (equal variances, a symmetric profile), where the
    frame may take any of the shape's symmetric poses. It may be a reflection (det -1).
    """
    x = points.detach()
    cov = x.transpose(1, 2) @ x / x.shape[1]
    axes = torch.linalg.eigh(cov.double())[1].flip(-1).to(x.dtype)  # eigh: ascending eigenvalues
    skew = ((x @ axes) ** 3).mean(1)  # (B, 3)
    sign = torch.where(skew < 0, -1.0, 1.0).to(x.dtype)
    return axes * sign[:, None, :]


def canonical_rotation(points: np.ndarray) -> np.ndarray:
    """(3, 3) proper rotation R taking a centred cloud (N, 3) m into its canonical frame: x' = R x.

    The principal axes as rows, the last one flipped if needed so that R is a
    rotation (a grasp of a right hand must not be mirrored).
    """
    axes = principal_axes(torch.as_tensor(np.asarray(points, dtype=np.float64))[None])[0].numpy()
    if np.linalg.det(axes) < 0:
        axes[:, 2] = -axes[:, 2]
    return axes.T
