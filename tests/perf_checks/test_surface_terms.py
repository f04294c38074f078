"""The optimiser's fused contact/penetration/others terms equal the plain autograd formulas, values and gradients."""
import numpy as np
import pytest
import torch

from t2g_core.hand.base import FINGERS
from t2g_core.hand.subset import VertexSubset, spread_vertex_ids
from t2g_core.optim import OptimConfig, build_object_field
from t2g_core.optim.contact_opt import energy
from t2g_core.optim.object_field import PART, REST, SDF


def _reference(skin, pose, betas, transl, fingers, field, cfg):
    """contact, penetration, max_depth and others as written out, through ObjectField.query and autograd."""
    vals = field.query(skin(pose, betas, transl).vertices)
    if cfg.mode == "finger_part":
        d = cfg.lambda_part * vals[..., PART] + cfg.lambda_rest * vals[..., SDF].abs()
    else:
        d = vals[..., SDF].abs()
    tips = torch.stack([d[:, skin.tip_vertex_ids[n]].min(dim=1).values for n in FINGERS], dim=1)
    use = torch.ones_like(fingers) if cfg.mode == "global" else fingers
    depth = (-vals[..., SDF]).clamp(min=0.0)
    others = (cfg.others_margin - vals[..., REST]).clamp(min=0.0).sum(1)
    return (tips * use).sum(1) / use.sum(1).clamp(min=1.0), (depth ** 2).sum(1), depth.max(1).values, others


@pytest.mark.parametrize("mode, w_others", [("global", 0.0), ("finger", 0.0), ("finger_part", 0.0),
                                             ("finger_part", 20.0), ("finger", 20.0)])
def test_terms_and_gradients_equal_autograd(openhand, rng, mode, w_others):
    skin = VertexSubset(openhand, spread_vertex_ids(openhand, 300))
    pts = np.random.default_rng(1).normal(size=(2000, 3)) * [0.03, 0.03, 0.06]
    field = build_object_field(pts, pts[:, 2] > 0.0, resolution=32)
    pose = openhand.named_pose("fist").repeat(8, 1) + torch.randn(8, 48, generator=rng) * 0.1
    palm = openhand(pose).vertices[:, openhand.palm_vertex_ids].mean(1)
    transl = -palm + torch.randn(8, 3, generator=rng) * 0.03  # palms near the centre: some vertices inside
    betas = torch.randn(8, 10, generator=rng) * 0.5
    fingers = torch.randint(0, 2, (8, 5), generator=rng).float()
    fingers[0] = 0.0  # no finger in use
    cfg = OptimConfig(mode=mode, w_others=w_others, others_margin=0.01)
    leaves = [x.clone().requires_grad_(True) for x in (pose, betas, transl)]
    ref = _reference(skin, *leaves, fingers, field, cfg)
    assert ref[1].min() < ref[1].max() and ref[1].max() > 0  # penetrating and free grasps
    others_on = w_others > 0 and mode == "finger_part"  # the term needs the named part
    if w_others:
        assert ref[3].max() > 0  # skin near the other part: the term and its gradient are not all zero
    weights = (3.0, 1e3, 0.0, 2.0 if others_on else 0.0)
    grads = torch.autograd.grad(sum(w * r.sum() for w, r in zip(weights, ref)), leaves)

    leaves2 = [x.clone().requires_grad_(True) for x in (pose, betas, transl)]
    terms = energy(skin, *leaves2, fingers, field, cfg, pose)
    got = [terms[k] for k in ("contact", "penetration", "max_depth", "others")]
    for g, want in zip(got, ref if others_on else (*ref[:3], torch.zeros_like(ref[3]))):
        assert torch.allclose(g, want.detach(), rtol=1e-5, atol=1e-7)
    fast = torch.autograd.grad(sum(w * g.sum() for w, g in zip(weights, got) if w), leaves2)
    for f, r in zip(fast, grads):
        assert torch.allclose(f, r, rtol=1e-4, atol=1e-5 * r.abs().max().item())
