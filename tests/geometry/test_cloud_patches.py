"""Convex patches of a cloud: the solid stand-in the hold check simulates."""
from __future__ import annotations

import numpy as np
import pytest
import trimesh
from scipy.spatial import Delaunay

from t2g_core.errors import InputError
from t2g_core.geometry.cloud_patches import convex_patches, hull_corners


def _inside_any(pieces, query: np.ndarray) -> np.ndarray:
    return np.any([Delaunay(v).find_simplex(query, tol=1e-9) >= 0 for v, _ in pieces], axis=0)


def test_the_patches_cover_the_cloud_and_are_solids():
    pts = trimesh.creation.box((0.06, 0.04, 0.1)).sample(1500, seed=0)
    pieces = convex_patches(pts, 16)
    assert 1 <= len(pieces) <= 16
    for verts, tris in pieces:
        assert tris.max() < len(verts)
        assert trimesh.Trimesh(verts, tris).convex_hull.volume > 0
    assert _inside_any(pieces, pts).all()  # a patch's hull holds the patch


def test_a_flat_plate_gets_the_thickness_it_is_given():
    rng = np.random.default_rng(1)
    plate = np.c_[rng.uniform(-0.05, 0.05, (400, 2)), np.zeros(400)]
    pieces = convex_patches(plate, 4, thickness=0.002)
    assert pieces
    for verts, _ in pieces:
        np.testing.assert_allclose(np.ptp(verts[:, 2]), 0.002, atol=1e-9)


def test_a_ring_keeps_its_opening():
    """A handle's opening is where fingers go: one hull of the whole ring would fill it."""
    ring = trimesh.creation.torus(major_radius=0.03, minor_radius=0.005).sample(2000, seed=0)
    pieces = convex_patches(ring, 32)
    assert not _inside_any(pieces, np.array([[0.0, 0.0, 0.0], [0.012, 0.0, 0.0], [0.0, -0.02, 0.0]])).any()
    assert _inside_any(pieces, ring).all()


def test_deterministic_for_a_seed_and_refuses_bad_input():
    pts = np.random.default_rng(2).normal(size=(300, 3)) * 0.02
    a, b = convex_patches(pts, 8, seed=3), convex_patches(pts, 8, seed=3)
    assert all(np.array_equal(x[0], y[0]) for x, y in zip(a, b, strict=True))
    with pytest.raises(InputError, match="at least"):
        convex_patches(pts[:3], 2)
    with pytest.raises(InputError, match="num_patches"):
        convex_patches(pts, 0)


def test_hull_corners_name_the_points_on_the_hull():
    cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=np.float64) * 0.01
    pts = np.concatenate([[[0.005, 0.005, 0.005]], cube])  # the centre first: not a corner
    ids, tris = hull_corners(pts)
    assert sorted(ids.tolist()) == list(range(1, 9))
    assert trimesh.Trimesh(pts[ids], tris, process=False).area == pytest.approx(6e-4)  # the six 1 cm faces
    assert hull_corners(np.c_[cube[:, :2], np.zeros(8)]) is None  # one plane: no solid
