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


def test_rank_key_puts_palmar_contact_first_among_grasps_on_the_part():
    share, pen, tip = np.ones(3), np.zeros(3), np.zeros(3)
    key = rank_key(share, pen, tip, palmar_share=np.array([1.0, 0.4, np.nan]))
    assert key[0] > key[1] > key[2]  # no touching skin counts as none of it palmar
    # Contact on the part still weighs more: all of it there, none palmar, beats under half of it there.
    off_part = rank_key(np.array([0.45]), np.zeros(1), np.zeros(1), palmar_share=np.ones(1))
    assert key[2] > off_part[0]


def test_palmar_share_is_high_against_the_palm_and_low_against_the_back_of_the_hand():
    import torch

    from t2g_core.data.grasps.scene import hand_kit
    from t2g_core.hand import load_hand
    from t2g_core.optim import build_object_field
    from t2g_core.pipeline.scoring import palmar_mask, score_grasps

    hand = load_hand("openhand")
    mask = palmar_mask(hand)
    np.testing.assert_array_equal(mask, hand_kit(hand).palmar)  # as the ground truth's filter takes it
    with torch.no_grad():
        rest = hand(torch.zeros(1, 48))
    verts, joints = rest.vertices[0].numpy().astype(np.float64), rest.joints[0].numpy().astype(np.float64)
    normal = hand_kit(hand).local_palm
    centre = (joints[0] + joints[9]) / 2  # between the wrist and the middle finger's knuckle
    u = np.cross(normal, [1.0, 0.0, 0.0]) if abs(normal[0]) < 0.9 else np.cross(normal, [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    w = np.cross(normal, u)
    grid = np.stack(np.meshgrid(np.linspace(-0.02, 0.02, 25), np.linspace(-0.02, 0.02, 25)), -1).reshape(-1, 2)
    tips = {f: torch.arange(3) for f in ("thumb", "index", "middle", "ring", "little")}
    v = torch.as_tensor(verts[None], dtype=torch.float32)
    shares = []
    for side in (1.0, -1.0):  # a plate touching the palm, then one touching the back of the hand
        along = (verts - centre) @ (side * normal)
        under = np.linalg.norm((verts - centre) - along[:, None] * side * normal, axis=1) < 0.02  # below the plate
        reach = along[under].max()
        plate = centre + side * normal * (reach + 0.001) + grid[:, :1] * u + grid[:, 1:] * w
        scores = score_grasps(v, tips, np.ones((1, 5)), plate, np.zeros(len(plate), np.int64), ("body",), "body",
                              build_object_field(plate), palmar_mask=mask)
        shares.append(float(scores["palmar_share"][0]))
    assert shares[0] > 0.9 and shares[1] < 0.3, shares
    assert "palmar_share" not in score_grasps(v, tips, np.ones((1, 5)), plate, np.zeros(len(plate), np.int64),
                                              ("body",), "body", build_object_field(plate))
