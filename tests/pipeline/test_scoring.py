"""The pipeline's per-grasp contact counts and ranking key."""
from __future__ import annotations

import numpy as np

from t2g_core.pipeline.scoring import CONTACT_M, contact_pairs, rank_key


def test_contact_pairs_match_brute_force_distances():
    rng = np.random.default_rng(4)
    points = rng.uniform(-0.03, 0.03, (300, 3))
    vertices = rng.uniform(-0.03, 0.03, (1, 1, 3)) + rng.normal(0.0, 0.01, (7, 50, 3))
    vertices[6] += 1.0  # a hand far from the cloud touches nothing
    grasp_of, point_of = contact_pairs(vertices, points)
    dist = np.linalg.norm(vertices[:, :, None] - points[None, None], axis=-1).min(1)  # (G, N)
    want_g, want_p = np.nonzero(dist <= CONTACT_M)
    np.testing.assert_array_equal(grasp_of, want_g)
    np.testing.assert_array_equal(point_of, want_p)
    assert len(grasp_of) and 6 not in grasp_of
    assert not len(contact_pairs(vertices + 1.0, points)[0])  # no hand near: no pair at all


def test_rank_key_prefers_the_part_then_less_penetration():
    key = rank_key(np.array([1.0, 0.5, 1.0]), np.array([0.0, 0.0, 0.4]), np.array([0.0, 0.0, 0.0]))
    assert key[0] > key[2] > key[1]


def test_part_confidence_is_the_mean_part_probability_over_the_contact_points():
    import torch

    from t2g_core.optim import build_object_field
    from t2g_core.pipeline.scoring import score_grasps

    rng = np.random.default_rng(5)
    points = rng.uniform(-0.03, 0.03, (400, 3))
    labels = (points[:, 0] > 0).astype(np.int64)               # 0: body, 1: handle
    prob = np.clip(0.5 + 20 * points[:, 0], 0.0, 1.0)            # the handle's probability grows with x
    vertices = rng.uniform(-0.03, 0.03, (1, 1, 3)) + rng.normal(0.0, 0.01, (5, 60, 3))
    vertices[4] += 1.0                                          # touches nothing
    tips = {f: torch.arange(3) for f in ("thumb", "index", "middle", "ring", "little")}
    scores = score_grasps(torch.as_tensor(vertices, dtype=torch.float32), tips, np.ones((5, 5)), points, labels,
                          ("body", "handle"), "handle", build_object_field(points), part_probability=prob)
    dist = np.linalg.norm(vertices[:, :, None] - points[None, None], axis=-1).min(1)
    want = [prob[d <= CONTACT_M].mean() if (d <= CONTACT_M).any() else 0.0 for d in dist]
    np.testing.assert_allclose(scores["part_confidence"], want, atol=1e-5)
    assert scores["part_confidence"][4] == 0.0 and 0.0 < scores["part_confidence"][:4].min()
    assert "part_confidence" not in score_grasps(torch.as_tensor(vertices, dtype=torch.float32), tips,
                                                 np.ones((5, 5)), points, labels, ("body", "handle"), "handle",
                                                 build_object_field(points))
