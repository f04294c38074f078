"""VertexSubset's written-out skinning, limits and self-collision equal smplx's full model and the hand's losses."""
import pytest
import torch
import trimesh
from scipy.spatial.transform import Rotation
from smplx.lbs import batch_rodrigues

from t2g_core.hand import load_hand
from t2g_core.hand.base import HandOutput
from t2g_core.hand.subset import VertexSubset, chain_order, rodrigues, spread_vertex_ids


def _params(rng, b, scale=0.5):
    pose = torch.randn(b, 48, generator=rng) * scale
    pose[0] = 0.0  # the flat hand: rotation vectors at zero
    return pose, torch.randn(b, 10, generator=rng), torch.randn(b, 3, generator=rng) * 0.1


def _grads(hand_fn, limit_fn, collide_fn, pose, betas, transl, wv, wj):
    p, b, t = (x.clone().requires_grad_(True) for x in (pose, betas, transl))
    out = hand_fn(p, b, t)
    loss = (out.vertices * wv).sum() + (out.joints * wj).sum() + limit_fn(p).sum() + 1e3 * collide_fn(out).sum()
    loss.backward()
    return p.grad, b.grad, t.grad


@pytest.mark.parametrize("which", ["openhand", "mano_hand"])
def test_values_and_gradients_equal_the_full_model(which, request, rng):
    hand = request.getfixturevalue(which)
    ids = spread_vertex_ids(hand, 300)
    sub = VertexSubset(hand, ids)
    assert (sub.posedirs is not None) == (which == "mano_hand")  # both branches are exercised
    pose, betas, transl = _params(rng, 6)
    full, part = hand(pose, betas, transl), sub(pose, betas, transl)
    assert torch.allclose(part.vertices, full.vertices[:, ids], atol=1e-6)
    assert torch.allclose(part.joints, full.joints, atol=1e-6)
    assert torch.allclose(sub.limit_loss(pose), hand.limit_loss(pose), rtol=1e-5, atol=1e-6)
    assert torch.allclose(sub.self_collision_loss(full), hand.self_collision_loss(full), rtol=1e-5, atol=1e-10)

    wv, wj = torch.randn(6, len(ids), 3, generator=rng), torch.randn(6, 21, 3, generator=rng)

    def reference(p, b, t):
        out = hand(p, b, t)
        return type(out)(vertices=out.vertices[:, ids], joints=out.joints)

    ref = _grads(reference, hand.limit_loss, hand.self_collision_loss, pose, betas, transl, wv, wj)
    fast = _grads(sub, sub.limit_loss, sub.self_collision_loss, pose, betas, transl, wv, wj)
    for r, f in zip(ref, fast):
        assert torch.allclose(f, r, rtol=1e-4, atol=1e-5 * r.abs().max().item())


@pytest.mark.parametrize("which", ["openhand", "mano"])
def test_backward_passes_pass_gradcheck_in_double(which, mano_file, rng):
    hand = load_hand(which, mano_path=mano_file if which == "mano" else None)  # our own: .double() converts it
    sub = VertexSubset(hand, spread_vertex_ids(hand, 12)).double()
    pose, betas, transl = (x[:3].double().requires_grad_(True) for x in _params(rng, 3))

    def skin(p, b, t):
        out = sub(p, b, t)
        return out.vertices, out.joints

    assert torch.autograd.gradcheck(skin, (pose, betas, transl), fast_mode=True)
    wide = (torch.randn(3, 48, generator=rng, dtype=torch.float64) * 1.5).requires_grad_(True)
    assert sub.limit_loss(wide).min() > 0
    assert torch.autograd.gradcheck(sub.limit_loss, (wide,))
    joints = (skin(pose, betas, transl)[1].detach() * 0.4).requires_grad_(True)  # squeezed: spheres overlap

    def collide(j):
        return sub.self_collision_loss(HandOutput(vertices=j, joints=j))

    assert collide(joints).min() > 0
    assert torch.autograd.gradcheck(collide, (joints,))


def test_rodrigues_equals_smplx(rng):
    r = torch.randn(50, 3, generator=rng) * 2.0
    r[:5] = 0.0
    assert torch.allclose(rodrigues(r)[0], batch_rodrigues(r), atol=1e-6)


def test_chain_order_lists_a_root_and_equal_chains_level_by_level():
    order, chains = chain_order([-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14])  # MANO's tree
    assert chains == 5 and order == [0, 1, 4, 7, 10, 13, 2, 5, 8, 11, 14, 3, 6, 9, 12, 15]
    for bad in ([-1, 2, 0], [-1, 0, 1, 1], [-1, 0, 0, 1]):  # child first, branching chain, unequal chains
        with pytest.raises(ValueError):
            chain_order(bad)


def _rotations(rng, b, dtype=torch.float32):
    return batch_rodrigues(torch.randn(b, 3, generator=rng).to(dtype))


@pytest.mark.parametrize("which", ["openhand", "mano_hand"])
def test_posed_with_a_root_matrix_equals_the_full_model(which, request, rng):
    """``posed(root=R)`` turns the hand about its root joint as the pose's own global rotation would."""
    hand = request.getfixturevalue(which)
    ids = spread_vertex_ids(hand, 300)
    sub = VertexSubset(hand, ids)
    pose, betas, transl = _params(rng, 5)
    root = _rotations(rng, 5)
    as_pose = pose.clone()
    as_pose[:, :3] = torch.as_tensor(Rotation.from_matrix(root.double().numpy()).as_rotvec(), dtype=torch.float32)
    full = hand(as_pose, betas, transl)
    out = sub.posed(pose, betas, transl, root=root)  # pose[:, :3] is ignored
    assert torch.allclose(out.vertices, full.vertices[:, ids], atol=2e-6)
    assert torch.allclose(out.joints, full.joints, atol=2e-6)
    # the root joint does not move under the root rotation: at rest pose it is rest_root + transl
    rest = hand(torch.zeros_like(pose), betas, torch.zeros_like(transl)).joints[:, 0]
    assert torch.allclose(sub.root_joint(betas), rest, atol=1e-6)
    assert torch.allclose(out.normals.norm(dim=-1), torch.ones(5, len(ids)), atol=1e-5)
    if which != "openhand":
        return  # the synthetic MANO file's skin is no smooth surface: its mesh normals say little
    # a real hand's skin normals stay close to the posed mesh's own vertex normals
    mesh_n = torch.as_tensor(trimesh.Trimesh(full.vertices[1].double().numpy(), hand.faces_np,
                                             process=False).vertex_normals[ids.numpy()], dtype=torch.float32)
    assert (out.normals[1] * mesh_n).sum(-1).median() > 0.95


def test_posed_gradients_pass_gradcheck_in_double(rng):
    hand = load_hand("openhand")
    sub = VertexSubset(hand, spread_vertex_ids(hand, 12)).double()
    pose, betas, transl = (x[:3].double().requires_grad_(True) for x in _params(rng, 3))
    root = _rotations(rng, 3, torch.float64).requires_grad_(True)

    def skin(p, b, t, r):
        out = sub.posed(p, b, t, root=r)
        return out.vertices, out.joints, out.normals

    assert torch.autograd.gradcheck(skin, (pose, betas, transl, root), fast_mode=True)
    g = torch.autograd.grad(skin(pose, betas, transl, root)[0].sum(), pose)[0]
    assert torch.equal(g[:, :3], torch.zeros_like(g[:, :3]))  # the replaced rotation gets no gradient
    with pytest.raises(ValueError, match="not in the subset"):
        sub.rows([int(torch.argmax((~torch.isin(torch.arange(hand.num_vertices), sub.ids)).int()))])
