"""Grasp frames: building (G, 4, 4) transforms and expressing cloud points in them (metres)."""
from __future__ import annotations

import numpy as np


def frames(x: np.ndarray, y: np.ndarray, z: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """(G, 4, 4) homogeneous transforms with columns x, y, z (G, 3) and origin (G, 3)."""
    poses = np.zeros((len(x), 4, 4))
    poses[:, :3, 0], poses[:, :3, 1], poses[:, :3, 2], poses[:, :3, 3] = x, y, z, origin
    poses[:, 3, 3] = 1.0
    return poses


def to_grasp_frame(poses: np.ndarray, points: np.ndarray, dtype: type = np.float64) -> np.ndarray:
    """(3, G, N) of ``dtype``, coordinate first: cloud points (N, 3) m expressed in each grasp frame
    of poses (G, 4, 4). One matrix product for all frames; each coordinate's (G, N) plane is
    contiguous, which is what the box and band tests that follow run fastest on."""
    poses = np.asarray(poses, dtype=np.float64)
    rot = poses[:, :3, :3]
    axes = rot.transpose(2, 0, 1).reshape(-1, 3).astype(dtype)             # row (j, g): axis j of frame g
    shift = np.einsum("gij,gi->jg", rot, poses[:, :3, 3]).astype(dtype)     # (3, G)
    return (axes @ np.asarray(points, dtype=dtype).T).reshape(3, len(poses), -1) - shift[..., None]
