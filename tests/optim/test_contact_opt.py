"""The contact optimisation pulls the chosen fingers onto the named part without piercing it."""
import numpy as np
import pytest
import torch

from t2g_core.hand import load_hand
from t2g_core.hand.subset import VertexSubset, spread_vertex_ids
from t2g_core.optim import OptimConfig, build_object_field, optimise_grasps
from t2g_core.optim.object_field import PART, REST, SDF


@pytest.fixture(scope="module")
def setup():
    torch.manual_seed(0)
    hand = load_hand("openhand")
    skin = VertexSubset(hand, spread_vertex_ids(hand, 400))
    # a 4 x 4 x 16 cm bar; the named part is its upper half
    rng = np.random.default_rng(0)
    u = rng.uniform(-1, 1, size=(4000, 3)) * [0.02, 0.02, 0.08]
    axis = rng.integers(0, 3, 4000)
    sign = rng.choice([-1, 1], 4000)
    u[np.arange(4000), axis] = sign * np.array([0.02, 0.02, 0.08])[axis]
    field = build_object_field(u, u[:, 2] > 0, resolution=48)
    # palm of the flat hand (palm faces -y) held 3 cm off the bar's +y face, beside the upper half
    pose = hand.named_pose("pinch").repeat(4, 1)
    out = hand(pose)
    palm = out.vertices[0, hand.palm_vertex_ids].mean(0)
    transl = (torch.tensor([0.0, 0.05, 0.04]) - palm).repeat(4, 1) + torch.randn(4, 3) * 0.003
    return skin, field, pose, transl


def _tip_sdf(skin, field, res):
    out = skin(res.pose, res.betas, res.transl)
    vals = field.query(out.vertices)
    return torch.stack([vals[:, t, SDF].abs().min(1).values for t in skin.tip_vertex_ids.values()], 1), vals


def test_mode_none_changes_nothing(setup):
    skin, field, pose, transl = setup
    res = optimise_grasps(skin, pose, torch.zeros(4, 10), transl, torch.ones(4, 5), field, OptimConfig(mode="none"))
    assert torch.equal(res.pose, pose) and torch.equal(res.transl, transl)


def test_optimisation_brings_used_fingers_to_contact(setup):
    skin, field, pose, transl = setup
    fingers = torch.tensor([[1.0, 1, 0, 0, 0]]).repeat(4, 1)
    before = optimise_grasps(skin, pose, torch.zeros(4, 10), transl, fingers, field, OptimConfig(mode="none"))
    after = optimise_grasps(skin, pose, torch.zeros(4, 10), transl, fingers, field,
                            OptimConfig(mode="finger", iterations=150, lr_transl=1e-3))
    d0, _ = _tip_sdf(skin, field, before)
    d1, vals = _tip_sdf(skin, field, after)
    assert (d1[:, :2].mean() < 0.5 * d0[:, :2].mean())
    assert after.losses["max_depth"].max() < 0.01  # no deep piercing
    assert torch.isfinite(after.pose).all()


def test_part_perception_prefers_the_named_part(setup):
    skin, field, pose, transl = setup
    fingers = torch.tensor([[1.0, 1, 0, 0, 0]]).repeat(4, 1)
    cfg = dict(iterations=150, lr_transl=1e-3)
    plain = optimise_grasps(skin, pose, torch.zeros(4, 10), transl, fingers, field, OptimConfig(mode="finger", **cfg))
    part = optimise_grasps(skin, pose, torch.zeros(4, 10), transl, fingers, field,
                           OptimConfig(mode="finger_part", **cfg))

    def part_dist(res):
        out = skin(res.pose, res.betas, res.transl)
        vals = field.query(out.vertices)
        return torch.stack([vals[:, t, PART].min(1).values for t in list(skin.tip_vertex_ids.values())[:2]]).mean()

    assert part_dist(part) <= part_dist(plain) + 1e-4


def test_closure_is_low_for_opposed_tips_and_high_for_tips_on_one_side():
    from t2g_core.optim.contact_opt import closure

    rng = np.random.default_rng(0)
    u = rng.uniform(-1, 1, size=(6000, 3)) * 0.03  # a 6 cm cube's surface
    axis = rng.integers(0, 3, 6000)
    u[np.arange(6000), axis] = rng.choice([-1, 1], 6000) * 0.03
    field = build_object_field(u, resolution=48)
    tips = torch.arange(5).view(5, 1)
    opposed = torch.tensor([[-0.03, 0, 0], [0.03, 0, 0], [0.3, 0.3, 0.3], [0.3, -0.3, 0.3], [-0.3, 0.3, 0.3]])
    one_side = opposed.clone()
    one_side[1] = torch.tensor([-0.03, 0.01, 0.0])
    use = torch.tensor([[1.0, 1, 0, 0, 0]]).repeat(2, 1)
    verts = torch.stack([opposed, one_side]).requires_grad_(True)
    c = closure(verts, tips, use, field)
    assert c[0] < 0.05 and c[1] > 1.0, c  # opposed unit forces cancel; two on one face add up
    c.sum().backward()
    assert torch.isfinite(verts.grad).all() and verts.grad[:, 2:].abs().max() == 0  # unused fingers: no pull


def test_others_term_lifts_the_skin_off_the_other_part(setup):
    skin, field, pose, transl = setup
    fingers = torch.ones(4, 5)
    low = transl - torch.tensor([0.0, 0.0, 0.06])  # the palm beside the boundary of the two halves
    cfg = dict(mode="finger_part", iterations=150, lr_transl=1e-3)

    def closeness(res):  # (G,) m: the others term, from the field directly
        vals = field.query(skin(res.pose, res.betas, res.transl).vertices)
        return (0.005 - vals[..., REST]).clamp(min=0.0).sum(1)

    plain = optimise_grasps(skin, pose, torch.zeros(4, 10), low, fingers, field, OptimConfig(**cfg))
    lifted = optimise_grasps(skin, pose, torch.zeros(4, 10), low, fingers, field, OptimConfig(w_others=60.0, **cfg))
    assert torch.equal(plain.losses["others"], torch.zeros(4))  # off by default: not even looked up
    assert torch.allclose(lifted.losses["others"], closeness(lifted), atol=1e-6)
    assert closeness(plain).min() > 0 and closeness(lifted).sum() < 0.5 * closeness(plain).sum()


def test_bad_others_settings_are_refused():
    with pytest.raises(ValueError, match="w_others"):
        OptimConfig(w_others=-1.0)
    with pytest.raises(ValueError, match="others_margin"):
        OptimConfig(others_margin=0.0)


def test_dorsal_term_gradient_is_autograds_through_the_field(setup):
    from t2g_core.optim.contact_opt import _SurfaceTerms, tip_index

    skin, field, pose, transl = setup
    cfg = OptimConfig(w_dorsal=1.0, dorsal_margin=0.01)
    rng = np.random.default_rng(3)
    v = len(skin.ids)  # vertices scattered round the bar's surface, some inside, some near, some far
    xyz = torch.tensor(rng.uniform(-0.03, 0.03, (3, 2, v)) * np.array([1.0, 1.0, 3.0])[:, None, None],
                       dtype=torch.float32, requires_grad=True)
    dorsal = torch.as_tensor(rng.random(v) < 0.4)
    weight = torch.full((2, 5), 0.2)
    back = _SurfaceTerms.apply(xyz, field, tip_index(skin), weight, cfg, dorsal)[3]
    (grad,) = torch.autograd.grad(back.sum(), xyz)
    ref_xyz = xyz.detach().clone().requires_grad_(True)
    sdf = field.query(ref_xyz.movedim(0, -1), channels=(SDF,))[..., 0]
    ref = ((cfg.dorsal_margin - sdf).clamp_min(0.0) * dorsal).sum(1)
    (ref_grad,) = torch.autograd.grad(ref.sum(), ref_xyz)
    assert 0 < (ref > 0).sum() and torch.allclose(back, ref, atol=1e-6)
    assert torch.allclose(grad, ref_grad, atol=1e-5) and grad.abs().sum() > 0


def test_dorsal_term_lifts_the_back_of_the_hand_off_the_object(setup):
    from t2g_core.pipeline.scoring import palmar_mask

    skin, field, pose, transl = setup
    dorsal = torch.as_tensor(~palmar_mask(skin.hand)[skin.ids.numpy()])
    fingers = torch.ones(4, 5)
    # the back of the hand against the bar: the flat hand turned half round about its length
    turned = pose.clone()
    turned[:, 1] += np.pi
    cfg = dict(mode="finger", iterations=150, lr_transl=1e-3)

    def closeness(res):  # (G,) m: the dorsal term, from the field directly
        vals = field.query(skin(res.pose, res.betas, res.transl).vertices)
        return ((0.004 - vals[..., SDF]).clamp(min=0.0) * dorsal).sum(1)

    plain = optimise_grasps(skin, turned, torch.zeros(4, 10), transl, fingers, field, OptimConfig(**cfg),
                            dorsal=dorsal)
    lifted = optimise_grasps(skin, turned, torch.zeros(4, 10), transl, fingers, field,
                             OptimConfig(w_dorsal=30.0, **cfg), dorsal=dorsal)
    assert torch.equal(plain.losses["dorsal"], torch.zeros(4))  # off by default
    assert torch.allclose(lifted.losses["dorsal"], closeness(lifted), atol=1e-6)
    assert closeness(plain).sum() > 0 and closeness(lifted).sum() < 0.5 * closeness(plain).sum()
    with pytest.raises(ValueError, match="w_dorsal"):
        OptimConfig(w_dorsal=float("nan"))
