"""Distance fields of a cloud: signs, distances, part channel, gradients."""
import numpy as np
import torch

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
