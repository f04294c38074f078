"""The rotated row's mapping: ground-truth grasps seen in a rotated frame and mapped back give the same metrics."""
import numpy as np
import pytest
import torch

from t2g_core.domain.schema import SLICES
from t2g_core.eval import requests
from t2g_core.eval.measure import PerGrasp, measure, row_of
from t2g_core.eval.objects import load_objects
from t2g_core.hand import load_hand
from t2g_core.metrics import ObjectCache
from t2g_core.pipeline.scoring import palmar_mask


@pytest.fixture(scope="module")
def gt(eval_data):
    """(object, hand, vertices (2, V, 3), joints (2, 21, 3), part index per grasp) of two GT grasps."""
    obj = load_objects(eval_data, "test")[0]
    sel = requests.gt_selection(obj, 2)
    hand = load_hand(obj.gt_hand)
    vec = torch.as_tensor(obj.gt_vec[sel], dtype=torch.float32)
    with torch.no_grad():
        out = hand(vec[:, SLICES["pose"]], vec[:, SLICES["betas"]], vec[:, SLICES["transl"]])
    return obj, hand, out.vertices.double().numpy(), out.joints.double().numpy(), obj.gt_part[sel]


# A rotation whose entries are 0 and +-1: the round trip is exact in floating point.
QUARTER_TURNS = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])


def _seen_and_back(view, verts, joints, hand, parts, obj, cache):
    """Metrics of grasps returned in the view's frame and mapped back, and of the same left unmapped."""
    seen_verts, seen_joints = verts @ view.rotation.T, joints @ view.rotation.T  # as a pipeline returns them
    palmar = palmar_mask(hand)
    back = measure(view.to_canonical(seen_verts), hand.faces_np, view.to_canonical(seen_joints), parts, obj, cache,
                   palmar)
    unmapped = measure(seen_verts, hand.faces_np, seen_joints, parts, obj, cache, palmar)
    return back, unmapped


def test_known_rotation_of_gt_grasps_gives_the_same_metrics(gt):
    obj, hand, verts, joints, parts = gt
    view = requests.View(np.zeros((1, 3)), QUARTER_TURNS)
    with ObjectCache() as cache:
        ref = measure(verts, hand.faces_np, joints, parts, obj, cache, palmar_mask(hand))
        back, unmapped = _seen_and_back(view, verts, joints, hand, parts, obj, cache)
    assert row_of(back) == row_of(ref)
    for name in ("pd_cm", "siv_cm3", "sd_cm", "joints", "pred_parts", "in_contact"):
        assert np.array_equal(getattr(back, name), getattr(ref, name)), name
    # The GT grasps hold the part they were labelled with (the same contact rule), ...
    assert np.array_equal(ref.pred_parts, parts) and ref.in_contact.all()
    # ... and left in the rotated frame they would measure differently: the mapping matters.
    assert not np.allclose(unmapped.sd_cm, ref.sd_cm, atol=1e-3)
    assert not np.allclose(unmapped.joints, ref.joints)


def test_random_view_rotation_maps_back_within_rounding(gt):
    """The rotated row's own random rotation: geometry-based metrics agree to rounding. (Per-grasp SD is
    left out: the simulation amplifies 1e-17 m differences, so single grasps can differ.)"""
    obj, hand, verts, joints, parts = gt
    view = requests.input_view(obj, "rotated", "test", seed=3)
    with ObjectCache() as cache:
        ref = measure(verts, hand.faces_np, joints, parts, obj, cache, palmar_mask(hand))
        back, _ = _seen_and_back(view, verts, joints, hand, parts, obj, cache)
    for name in ("pd_cm", "siv_cm3", "joints"):
        assert np.allclose(getattr(back, name), getattr(ref, name), atol=1e-6), name
    assert np.array_equal(back.pred_parts, ref.pred_parts) and np.array_equal(back.in_contact, ref.in_contact)


def test_pooled_row_is_the_summary_of_all_grasps(gt):
    obj, hand, verts, joints, parts = gt
    with ObjectCache() as cache:
        one = measure(verts[:1], hand.faces_np, joints[:1], parts[:1], obj, cache, palmar_mask(hand))
        two = measure(verts[1:], hand.faces_np, joints[1:], parts[1:], obj, cache, palmar_mask(hand))
    pooled = PerGrasp.concat([one, two])
    row = row_of(pooled)
    assert row["n_grasps"] == 2
    assert row["pd_cm"] == pytest.approx(np.mean(np.r_[one.pd_cm, two.pd_cm]))
    assert row["sd_cm_std"] == pytest.approx(np.std(np.r_[one.sd_cm, two.sd_cm]))
    assert row["part_acc"] == pytest.approx(100.0 * np.mean(pooled.pred_parts == pooled.target_parts))
