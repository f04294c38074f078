"""Exact inside tests and signed distances to a closed mesh (for metrics; metres, negative inside).

Inside tests are ray-parity tests through Embree (trimesh + embreex); they assume a watertight mesh (``validate.check_mesh``). Pass a
``trimesh.Trimesh`` instead of a ``PartMesh`` to reuse its ray accelerator across calls.
"""
from __future__ import annotations

import numpy as np
import trimesh

from t2g_core.errors import InputError
from t2g_core.geometry.part_mesh import PartMesh

MeshLike = PartMesh | trimesh.Trimesh
CHUNK = 4096  # points per closest-point query


def as_trimesh(mesh: MeshLike) -> trimesh.Trimesh:
    """The mesh as a ``trimesh.Trimesh`` (a Trimesh is returned as is, keeping its caches)."""
    return mesh if isinstance(mesh, trimesh.Trimesh) else mesh.to_trimesh()


def _points(points: np.ndarray) -> tuple[np.ndarray, tuple[int, ...]]:
    pts = np.asarray(points, dtype=np.float64)
    if pts.shape[-1:] != (3,):
        raise InputError(f"points must have shape (..., 3), got {pts.shape}")
    return pts.reshape(-1, 3), pts.shape[:-1]


def contains(mesh: MeshLike, points: np.ndarray) -> np.ndarray:
    """Boolean (...) array: which of ``points`` (..., 3) m lie inside the closed ``mesh``."""
    flat, shape = _points(points)
    if len(flat) == 0:
        return np.zeros(shape, dtype=bool)
    return np.asarray(as_trimesh(mesh).contains(flat), dtype=bool).reshape(shape)


def signed_distance(mesh: MeshLike, points: np.ndarray) -> np.ndarray:
    """Exact signed distance (...) m from ``points`` (..., 3) to the surface: negative inside, positive outside.

    (trimesh's own ``signed_distance`` uses the opposite sign.)
    """
    flat, shape = _points(points)
    if len(flat) == 0:
        return np.zeros(shape)
    tm = as_trimesh(mesh)
    # Chunks bound trimesh's candidate-face memory (it refuses very large queries far from the surface).
    dist = np.concatenate([trimesh.proximity.closest_point(tm, flat[i:i + CHUNK])[1]
                           for i in range(0, len(flat), CHUNK)])
    inside = np.asarray(tm.contains(flat), dtype=bool)
    return np.where(inside, -dist, dist).reshape(shape)
