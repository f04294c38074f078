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
    """(G, N, 3) of ``dtype``: cloud points (N, 3) m expressed in each grasp frame of poses (G, 4, 4)."""
    poses = np.asarray(poses, dtype=np.float64)
    rot = poses[:, :3, :3]
    shift = np.matmul(poses[:, None, :3, 3], rot).astype(dtype)         # (G, 1, 3)
    return np.matmul(np.asarray(points, dtype=dtype)[None], rot.astype(dtype)) - shift
