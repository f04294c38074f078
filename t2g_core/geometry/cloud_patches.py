"""A solid stand-in for an object known only as a point cloud: convex patches of its surface.

A physics engine needs convex pieces to move an object. VHACD decomposes a
closed mesh; a cloud (perhaps a partial view) has none, so the cloud is cut
into spatially compact patches (k-means on the positions) and each patch is
taken as its convex hull. A patch of a wall or a handle is then a thin slab
that follows the surface, so the hand meets the pieces where it meets the
cloud; a flat patch is given ``thickness`` so that its hull is a solid. The
cavities of cups and the openings of handles stay open wherever their
patches are small against them.
"""
from __future__ import annotations

import numpy as np
from scipy.cluster.vq import kmeans2
from scipy.spatial import ConvexHull, QhullError

from t2g_core.errors import InputError

MIN_PATCH_POINTS = 4  # a hull of a solid needs four points off one plane


def convex_patches(points: np.ndarray, num_patches: int = 32, *, thickness: float = 0.001,
                   seed: int = 0) -> list[tuple[np.ndarray, np.ndarray]]:
    """The convex pieces of a cloud (N, 3) m: up to ``num_patches`` (vertices (K, 3) m, triangles (T, 3)
    int) hulls, one per k-means patch of at least ``MIN_PATCH_POINTS`` points, each patch first given
    ``thickness`` m across its flattest direction (half to each side), so a flat one bounds a solid.
    Deterministic for a seed; the union of the hulls covers every point of a kept patch."""
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) < MIN_PATCH_POINTS:
        raise InputError(f"convex patches need a cloud of at least {MIN_PATCH_POINTS} points (N, 3), "
                         f"got {pts.shape}")
    if not 1 <= num_patches <= len(pts):
        raise InputError(f"num_patches must be 1 to the cloud's {len(pts)} points, got {num_patches}")
    _, label = kmeans2(pts, num_patches, minit="++", seed=np.random.default_rng(seed))
    pieces = []
    for k in range(num_patches):
        patch = pts[label == k]
        if len(patch) < MIN_PATCH_POINTS:
            continue
        centred = patch - patch.mean(0)
        flattest = np.linalg.eigh(centred.T @ centred)[1][:, 0]
        piece = hull_piece(np.concatenate([patch + 0.5 * thickness * flattest, patch - 0.5 * thickness * flattest]))
        if piece is not None:  # None: every point on one line, no solid to make of it
            pieces.append(piece)
    return pieces


def hull_piece(points: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """The convex hull of points (N, 3) m as (its vertices (K, 3) m, triangles (T, 3) int into them), or
    None when they span no solid (fewer than four, or all in one plane)."""
    hull = hull_corners(points)
    return None if hull is None else (points[hull[0]], hull[1])


def hull_corners(points: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """The convex hull of points (N, 3) m as (the ids (K,) of its vertices among the points, triangles
    (T, 3) int into those K), or None when they span no solid (fewer than four, or all in one plane)."""
    try:
        hull = ConvexHull(points)
    except (QhullError, ValueError):
        return None
    used, tris = np.unique(hull.simplices, return_inverse=True)
    return used, tris.reshape(-1, 3).astype(np.int64)
