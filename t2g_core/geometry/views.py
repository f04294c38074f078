"""Scene transforms and views as pure numpy functions: SO(3) rotation of an object with its grasps,
single-view partial clouds, resampling to a fixed point count.

Units: metres. A grasp is the 66-d vector of ``t2g_core.domain.schema``. Its
``transl`` is the hand model's translation parameter: MANO (smplx) rotates
the hand about its root joint j0 (which depends on the betas), then adds
``transl``. Rotating the whole hand-object scene by R about the frame origin
therefore gives global orientation R @ R_g and ``transl' = R (transl + j0) - j0``.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull
from scipy.spatial.transform import Rotation

from t2g_core.domain.schema import SLICES

GLOBAL_ORIENT = slice(0, 3)


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    """A uniformly random rotation matrix (3, 3)."""
    return Rotation.random(random_state=rng).as_matrix()


def random_rotations(n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` uniformly random rotation matrices (n, 3, 3)."""
    return Rotation.random(n, random_state=rng).as_matrix().reshape(n, 3, 3)


def rotate_grasps(grasps: np.ndarray, rotation: np.ndarray, root_joints: np.ndarray) -> np.ndarray:
    """Grasp vectors (G, 66) after rotating the scene about the origin.

    rotation: (3, 3), or (G, 3, 3) one per grasp. root_joints: (G, 3) or (3,)
    rest position of each hand's root joint for its betas (hand frame, zero
    pose, zero transl), metres. Returns a new array of the input's dtype.
    """
    src = np.asarray(grasps)
    g = src.astype(np.float64)
    r = np.broadcast_to(np.asarray(rotation, dtype=np.float64), (g.shape[0], 3, 3))
    j0 = np.broadcast_to(np.asarray(root_joints, dtype=np.float64), (g.shape[0], 3))
    orient = Rotation.from_matrix(r) * Rotation.from_rotvec(g[:, GLOBAL_ORIENT])
    g[:, GLOBAL_ORIENT] = orient.as_rotvec()
    t = SLICES["transl"]
    g[:, t] = np.einsum("gij,gj->gi", r, g[:, t] + j0) - j0
    return g.astype(src.dtype)


def translate_grasps(grasps: np.ndarray, offset: np.ndarray) -> np.ndarray:
    """Grasp vectors (G, 66) after translating the scene by ``offset`` (3,) metres."""
    g = np.array(grasps, copy=True)
    g[:, SLICES["transl"]] += np.asarray(offset, dtype=g.dtype)
    return g


def hidden_point_removal(points: np.ndarray, viewpoint: np.ndarray, radius_exponent: float = 1.5) -> np.ndarray:
    """Indices of the points visible from ``viewpoint`` (Katz, Tal, Basri 2007, "Direct visibility of point sets").

    Spherical flipping about the viewpoint, then the convex hull: points on
    the hull are visible. points: (N, 3), viewpoint: (3,) m -> sorted (K,) int.
    The flipping radius is max distance * 10**radius_exponent: larger keeps more points near
    silhouettes, and beyond ~2.5 the hull loses precision and keeps hidden points too.
    """
    p = np.asarray(points, dtype=np.float64) - np.asarray(viewpoint, dtype=np.float64)
    norm = np.linalg.norm(p, axis=1, keepdims=True).clip(1e-12)
    radius = norm.max() * 10.0**radius_exponent
    flipped = p + 2.0 * (radius - norm) * p / norm
    hull = ConvexHull(np.vstack([flipped, np.zeros((1, 3))]))
    visible = hull.vertices[hull.vertices < len(p)]
    return np.sort(visible)


def random_viewpoint(
    points: np.ndarray, rng: np.random.Generator, distance: tuple[float, float] = (0.4, 1.0)
) -> np.ndarray:
    """A camera position (3,) m in a uniformly random direction from the cloud's centroid,
    at a random distance in ``distance`` (metres; a tabletop depth camera's range)."""
    d = rng.normal(size=3)
    d /= np.linalg.norm(d)
    return np.asarray(points).mean(0) + d * rng.uniform(*distance)


def resample_indices(count: int, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` indices into ``count`` items: without replacement when possible, else every item
    once plus random repeats, in random order. -> (n,) int."""
    if count < 1:
        raise ValueError("cannot resample from an empty set")
    if count >= n:
        return rng.choice(count, size=n, replace=False)
    idx = np.concatenate([np.arange(count), rng.integers(0, count, size=n - count)])
    return rng.permutation(idx)
