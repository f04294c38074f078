"""HandModel: shapes, dtypes, gradients, translation, devices."""
from __future__ import annotations

import copy

import pytest
import torch

from t2g_core import InputError
from t2g_core.hand import NUM_JOINTS, HandOutput


@pytest.mark.parametrize("batch", [1, 1024])
def test_forward_shapes_and_dtypes(openhand, batch):
    gen = torch.Generator().manual_seed(batch)
    pose = 0.3 * torch.randn(batch, 48, generator=gen)
    betas = torch.randn(batch, 10, generator=gen)
    with torch.no_grad():
        out = openhand(pose, betas, torch.zeros(batch, 3))
    assert isinstance(out, HandOutput)
    assert out.vertices.shape == (batch, openhand.num_vertices, 3)
    assert out.joints.shape == (batch, NUM_JOINTS, 3)
    assert out.vertices.dtype == torch.float32 and out.joints.dtype == torch.float32
    assert torch.isfinite(out.vertices).all()


def test_mano_backend_shapes(mano_hand):
    out = mano_hand(torch.zeros(2, 48), torch.zeros(2, 10), torch.zeros(2, 3))
    assert out.vertices.shape == (2, 778, 3)
    assert out.joints.shape == (2, 21, 3)


def test_fingertip_joints_are_the_anchor_vertices(openhand):
    out = openhand(0.2 * torch.randn(3, 48))
    assert torch.equal(out.joints[:, 16:], out.vertices[:, openhand.tip_anchor_ids])


@pytest.mark.parametrize("hand", ["openhand", "mano_hand"])
def test_rest_root_joint_is_the_skinned_root_at_zero_pose(hand, request):
    model = request.getfixturevalue(hand)
    betas = 2.0 * torch.randn(6, 10, generator=torch.Generator().manual_seed(1))
    with torch.no_grad():
        skinned = model(torch.zeros(6, 48), betas).joints[:, 0]
    root = model.rest_root_joint(betas)
    assert root.shape == (6, 3)
    torch.testing.assert_close(root, skinned, atol=1e-6, rtol=0)
    assert not torch.allclose(root[0], root[1])  # the betas move it


def test_rest_joints_match_zero_pose(openhand):
    out = openhand(torch.zeros(1, 48))
    assert torch.allclose(out.joints[0, :16], openhand.rest_joints, atol=1e-6)
    assert out.joints[0, 0].norm() < 1e-3  # the wrist joint is the origin


def test_translation_moves_everything(openhand):
    pose = 0.2 * torch.randn(2, 48)
    shift = torch.tensor([[0.1, -0.2, 0.3], [0.0, 0.5, 0.0]])
    a, b = openhand(pose), openhand(pose, transl=shift)
    assert torch.allclose(b.vertices - a.vertices, shift[:, None].expand_as(a.vertices), atol=1e-6)
    assert torch.allclose(b.joints - a.joints, shift[:, None].expand_as(a.joints), atol=1e-6)


def test_gradients_reach_pose_betas_and_transl(openhand):
    pose = (0.2 * torch.randn(4, 48)).requires_grad_(True)
    betas = torch.zeros(4, 10, requires_grad=True)
    transl = torch.zeros(4, 3, requires_grad=True)
    out = openhand(pose, betas, transl)
    (out.vertices.square().sum() + out.joints.square().sum()).backward()
    for t in (pose, betas, transl):
        assert t.grad is not None and torch.isfinite(t.grad).all() and t.grad.abs().sum() > 0


def test_bad_shapes_raise_input_error(openhand):
    with pytest.raises(InputError, match="pose"):
        openhand(torch.zeros(2, 45))
    with pytest.raises(InputError, match="betas"):
        openhand(torch.zeros(2, 48), torch.zeros(3, 10))


def test_module_has_only_buffers(openhand):
    assert list(openhand.parameters()) == []
    names = dict(openhand.named_buffers())
    assert "faces" in names and "frames" in names


def test_to_converts_every_buffer(openhand):
    # .to() reaches all buffers (the same path as .to(device)); index buffers stay integers
    hand64 = copy.deepcopy(openhand).to(torch.float64)
    pose = 0.3 * torch.randn(2, 48)
    out = hand64(pose.double())
    assert out.vertices.dtype == torch.float64 and hand64.frames.dtype == torch.float64
    assert hand64.faces.dtype == torch.long
    assert all(t.dtype == torch.long for t in hand64.tip_vertex_ids.values())
    assert torch.allclose(out.vertices.float(), openhand(pose).vertices, atol=1e-5)
    assert hand64.self_collision_loss(out).dtype == torch.float64


@pytest.mark.skipif(not torch.cuda.is_available(), reason="no CUDA device")
def test_cuda_forward_matches_cpu():
    from t2g_core.hand import load_hand

    cpu = load_hand("openhand")
    gpu = load_hand("openhand", device="cuda")
    pose = 0.3 * torch.randn(8, 48)
    betas = torch.randn(8, 10)
    ref = cpu(pose, betas)
    out = gpu(pose.cuda().requires_grad_(True), betas.cuda())
    assert out.vertices.device.type == "cuda"
    assert torch.allclose(out.vertices.cpu(), ref.vertices, atol=1e-4)
    out.vertices.sum().backward()
    assert gpu.limit_loss(pose.cuda()).device.type == "cuda"
    assert gpu.self_collision_loss(out).shape == (8,)
    assert gpu.named_pose("pinch").device.type == "cuda"
