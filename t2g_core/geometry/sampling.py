"""Surface sampling of meshes and subsampling of clouds, deterministic per seed."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

from t2g_core.errors import InputError
from t2g_core.geometry.part_mesh import PartMesh

FPS_POOL = 16  # FPS runs on at most FPS_POOL * n random candidates: same spread, bounded cost


@dataclass
class SurfaceSample:
    """Points on a surface: points (n,3) m, unit outward normals (n,3), part labels (n,) int64 or None."""

    points: np.ndarray
    normals: np.ndarray
    labels: np.ndarray | None


def sample_surface(mesh: PartMesh, n: int = 2048, seed: int | None = None) -> SurfaceSample:
    """``n`` points drawn uniformly by area (``trimesh.sample``) with their faces' normals and labels."""
    if n < 1:
        raise InputError(f"sample count must be at least 1, got {n}")
    if len(mesh.faces) == 0:
        raise InputError("cannot sample a mesh without faces")
    tm = mesh.to_trimesh()
    if tm.area <= 0:
        raise InputError("cannot sample a mesh whose faces all have zero area")
    points, face = trimesh.sample.sample_surface(tm, int(n), seed=np.random.default_rng(seed))
    labels = None if mesh.face_labels is None else np.asarray(mesh.face_labels, dtype=np.int64)[face]
    return SurfaceSample(np.asarray(points, dtype=np.float64), np.asarray(tm.face_normals[face]), labels)


def farthest_point_indices(points: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """(n,) indices chosen greedily, each the farthest from those already chosen (start: random); needs n <= N."""
    pts = np.asarray(points, dtype=np.float32)
    chosen = np.empty(n, dtype=np.int64)
    chosen[0] = rng.integers(len(pts))
    dist = np.sum((pts - pts[chosen[0]]) ** 2, axis=1)
    for i in range(1, n):  # one vectorised pass over the points per chosen point
        chosen[i] = int(np.argmax(dist))
        np.minimum(dist, np.sum((pts - pts[chosen[i]]) ** 2, axis=1), out=dist)
    return chosen


def subsample_points(points: np.ndarray, n: int, seed: int | None = None, method: str = "random") -> np.ndarray:
    """Indices (n,) into ``points`` (N,3): ``random`` (without replacement) or ``fps`` (farthest point).

    Always returns ``n`` indices: when N < n every point appears once and the
    rest are random repeats. ``fps`` on large clouds runs on a random pool of
    ``FPS_POOL * n`` points first (farthest-point sampling is quadratic).
    """
    pts = np.asarray(points)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise InputError(f"points must be (N, 3), got {pts.shape}")
    if method not in ("random", "fps"):
        raise InputError(f"subsampling method must be 'random' or 'fps', got {method!r}")
    if n < 1 or len(pts) == 0:
        raise InputError(f"cannot take {n} points out of {len(pts)}")
    rng = np.random.default_rng(seed)
    total = len(pts)
    if total <= n:
        extra = rng.integers(total, size=n - total)
        return np.concatenate([rng.permutation(total), extra])
    if method == "random":
        return rng.choice(total, size=n, replace=False)
    pool = np.arange(total) if total <= FPS_POOL * n else rng.choice(total, size=FPS_POOL * n, replace=False)
    return pool[farthest_point_indices(pts[pool], n, rng)]
