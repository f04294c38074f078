"""The packed Adamax and the per-grasp stop: the same steps as ``torch.optim.Adamax`` on the same energy,
grasps that converge stop early and keep what they had, the others run on."""
import numpy as np
import pytest
import torch

from t2g_core.hand import load_hand
from t2g_core.hand.subset import VertexSubset, spread_vertex_ids
from t2g_core.optim import OptimConfig, build_object_field, optimise_grasps
from t2g_core.optim.contact_opt import energy, tip_index, total_energy


@pytest.fixture(scope="module")
def setup():
    gen = torch.Generator().manual_seed(0)
    hand = load_hand("openhand")
    skin = VertexSubset(hand, spread_vertex_ids(hand, 300))
    rng = np.random.default_rng(0)
    u = rng.uniform(-1, 1, size=(3000, 3)) * [0.02, 0.02, 0.08]  # a 4 x 4 x 16 cm bar
    axis = rng.integers(0, 3, 3000)
    u[np.arange(3000), axis] = rng.choice([-1, 1], 3000) * np.array([0.02, 0.02, 0.08])[axis]
    field = build_object_field(u, u[:, 2] > 0, resolution=32)
    g = 6
    pose = hand.named_pose("pinch").repeat(g, 1) + 0.05 * torch.randn(g, 48, generator=gen)
    palm = hand(pose[:1]).vertices[0, hand.palm_vertex_ids].mean(0)
    transl = (torch.tensor([0.0, 0.05, 0.04]) - palm) + 0.01 * torch.randn(g, 3, generator=gen)
    betas = 0.1 * torch.randn(g, 10, generator=gen)
    fingers = torch.tensor([[1.0, 1, 0, 0, 0], [1.0, 1, 1, 0, 0], [1.0, 1, 1, 1, 1]]).repeat(2, 1)
    return skin, field, pose, betas, transl, fingers


def reference(skin, pose, betas, transl, fingers, field, cfg):
    """The optimiser as it was: torch.optim.Adamax over three leaves, the weighted terms summed."""
    tips, pose0 = tip_index(skin), pose.clone()
    p, b, t = (v.clone().requires_grad_(True) for v in (pose, betas, transl))
    opt = torch.optim.Adamax([{"params": [p], "lr": cfg.lr_pose}, {"params": [b], "lr": cfg.lr_betas},
                              {"params": [t], "lr": cfg.lr_transl}])
    for _ in range(cfg.iterations):
        opt.zero_grad(set_to_none=True)
        terms = energy(skin, p, b, t, fingers, field, cfg, pose0, tips)
        sum(w * terms[k].sum() for k, w in cfg.weights.items()).backward()
        opt.step()
    return p.detach(), b.detach(), t.detach()


@pytest.mark.parametrize("mode", ["finger_part", "global"])
def test_without_tolerance_the_steps_equal_torch_adamax(setup, mode):
    skin, field, pose, betas, transl, fingers = setup
    cfg = OptimConfig(mode=mode, iterations=40)
    res = optimise_grasps(skin, pose, betas, transl, fingers, field, cfg)
    p, b, t = reference(skin, pose, betas, transl, fingers, field, cfg)
    torch.testing.assert_close(res.pose, p, rtol=0, atol=1e-6)
    torch.testing.assert_close(res.betas, b, rtol=0, atol=1e-7)
    torch.testing.assert_close(res.transl, t, rtol=0, atol=1e-7)
    assert torch.equal(res.iterations, torch.full((6,), 40))
    assert not torch.allclose(res.pose, pose)  # it did move


def test_total_energy_is_the_weighted_sum(setup):
    skin, field, pose, betas, transl, fingers = setup
    cfg = OptimConfig()
    terms = energy(skin, pose, betas, transl, fingers, field, cfg, pose, tip_index(skin))
    want = sum(w * terms[k] for k, w in cfg.weights.items())
    torch.testing.assert_close(total_energy(terms, cfg), want)


def test_converged_grasps_stop_and_keep_their_parameters(setup):
    skin, field, pose, betas, transl, fingers = setup
    full = OptimConfig(iterations=150)
    early = OptimConfig(iterations=150, tolerance=0.02, window=10)
    a = optimise_grasps(skin, pose, betas, transl, fingers, field, full)
    e = optimise_grasps(skin, pose, betas, transl, fingers, field, early)
    assert (e.iterations % 10 == 0).all() and (e.iterations >= 10).all()
    assert (e.iterations < 150).any()  # some stopped early
    # A stopped grasp is exactly the full run's grasp at its stopping iteration: the others'
    # presence in the batch changes nothing (grasps are independent).
    for n in e.iterations.unique().tolist():
        g = (e.iterations == n).nonzero().squeeze(1)
        ref = optimise_grasps(skin, pose[g], betas[g], transl[g], fingers[g], field, OptimConfig(iterations=n))
        torch.testing.assert_close(e.pose[g], ref.pose, rtol=0, atol=1e-5)
        torch.testing.assert_close(e.transl[g], ref.transl, rtol=0, atol=1e-6)
    # Stopping costs little energy: within the tolerance's reach of running everything.
    e_full, e_early = total_energy(a.losses, full), total_energy(e.losses, early)
    assert (e_early <= e_full * 1.5 + 1e-3).all(), (e_early, e_full)


def test_the_returned_losses_are_those_of_the_returned_parameters(setup):
    skin, field, pose, betas, transl, fingers = setup
    cfg = OptimConfig(iterations=30, tolerance=0.05, window=5)
    res = optimise_grasps(skin, pose, betas, transl, fingers, field, cfg)
    again = energy(skin, res.pose, res.betas, res.transl, fingers, field, cfg, pose, tip_index(skin))
    for k, v in res.losses.items():
        torch.testing.assert_close(v, again[k].detach())


def test_inputs_are_not_modified_and_bad_settings_are_refused(setup):
    skin, field, pose, betas, transl, fingers = setup
    before = pose.clone()
    optimise_grasps(skin, pose, betas, transl, fingers, field, OptimConfig(iterations=3, tolerance=0.1, window=1))
    assert torch.equal(pose, before)
    with pytest.raises(ValueError, match="tolerance"):
        OptimConfig(tolerance=-0.1)
    with pytest.raises(ValueError, match="window"):
        OptimConfig(window=0)
