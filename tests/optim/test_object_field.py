"""Distance fields of a cloud: signs, distances, part channel, gradients."""
import numpy as np
import torch
import trimesh

from t2g_core.optim.object_field import PART, REST, SDF, build_object_field


def _sphere(n=3000, r=0.05, seed=0):
    v = np.random.default_rng(seed).normal(size=(n, 3))
    return r * v / np.linalg.norm(v, axis=1, keepdims=True)


def test_sphere_cloud_signed_distance():
    pts = _sphere()
    f = build_object_field(pts, resolution=48)
    q = torch.tensor([[0.0, 0, 0], [0.02, 0, 0], [0.08, 0, 0], [0, 0.07, 0]])
    sdf = f.query(q)[:, SDF].numpy()
    assert sdf[0] < -0.04 and sdf[1] < -0.02  # filled interior
    assert abs(sdf[2] - 0.03) < 0.004 and abs(sdf[3] - 0.02) < 0.004  # outside: distance to the shell


def test_part_and_rest_channels_follow_the_mask():
    pts = _sphere()
    mask = pts[:, 0] > 0
    f = build_object_field(pts, mask, resolution=48)
    q = torch.tensor([[0.07, 0, 0], [-0.07, 0, 0]])
    v = f.query(q).numpy()
    assert v[0, PART] < 0.025 and v[0, REST] > 0.05
    assert v[1, REST] < 0.025 and v[1, PART] > 0.05
    # no other part: the part channel is the whole object and the rest channel far everywhere
    for whole in (np.zeros(len(pts), bool), np.ones(len(pts), bool), None):
        w = build_object_field(pts, whole, resolution=48).query(q).numpy()
        assert np.allclose(w[:, PART], w[:, SDF] + 0.002, atol=1e-5) and np.allclose(w[:, REST], 1.0)


def test_gradient_points_away_from_the_surface_and_outside_grid_grows():
    f = build_object_field(_sphere(), resolution=48)
    q = torch.tensor([[0.07, 0.0, 0.0]], requires_grad=True)
    f.query(q)[:, SDF].sum().backward()
    assert q.grad[0, 0] > 0.5
    far = f.query(torch.tensor([[0.5, 0, 0], [1.0, 0, 0]]))[:, SDF]
    assert far[1] > far[0] > 0.3


def _surface(mesh: trimesh.Trimesh, n: int = 2048, seed: int = 0) -> np.ndarray:
    return np.asarray(trimesh.sample.sample_surface(mesh, n, seed=seed)[0])


def test_a_part_too_thin_to_fill_is_inside():
    # a 1.2 cm thick handle: the voxelised shell covers it whole, so only the two-sided test finds its inside
    bar = _surface(trimesh.creation.box(extents=(0.2, 0.03, 0.012)))
    sdf = build_object_field(bar, resolution=48).query(torch.tensor([[0.0, 0, 0], [0.06, 0.005, 0]]))[:, SDF]
    assert (sdf < 0).all(), sdf


def test_a_handle_opening_and_a_cup_cavity_stay_outside():
    ring = _surface(trimesh.creation.torus(major_radius=0.016, minor_radius=0.005))  # a 2.2 cm opening
    assert build_object_field(ring, resolution=48).query(torch.zeros(1, 3))[0, SDF] > 0.004
    tube = _surface(trimesh.creation.annulus(r_min=0.04, r_max=0.045, height=0.1), 4096)  # open walls
    q = torch.tensor([[0.03, 0.0, 0.0], [0.0, -0.03, 0.02], [0.055, 0.0, 0.0]])
    assert (build_object_field(tube, resolution=48).query(q)[:, SDF] > 0.004).all()
