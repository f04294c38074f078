"""Skin only a subset of a hand's vertices, with exactly the full model's joints.

The contact optimisation needs the fingertips and a few hundred vertices
spread over the skin, not all of them; skinning cost grows with the vertex
count, so it runs on this subset and the full mesh is posed once at the end.

The maths is smplx's linear blend skinning (``smplx.lbs.lbs``, as in its MANO
layer) restricted to the subset and arranged for the optimiser's small
batches, where the count of tensor ops (each also a node of the backward
pass) costs more than the arithmetic:
- joints come from the full model's regressor applied to the template and
  the shape directions once, up front (joints are linear in betas);
- pose correctives are skipped when the hand has none (the open hand);
- the kinematic chain is composed one tree level at a time (3 batched
  products for MANO's root and 5 chains of 3 instead of 15 sequential ones);
- the whole pass, pose to vertices and joints, is one autograd node with its
  backward pass written out (``_Skin``), and so are the joint limits and the
  self-collision term (``_Limits``, ``_SelfCollision``);
- vertices are kept coordinate-major, (B, 3, S): per-coordinate planes are
  what elementwise CPU kernels run fastest on.
Values and gradients equal smplx's full mesh at the subset rows, and the
hand's own losses, to float precision (tests/hand/test_subset.py, tests/perf_checks).
First-order only (no double backward).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
import torch.nn.functional as F
import trimesh

from t2g_core.hand.base import FINGERS, NUM_BETAS, NUM_JOINTS, NUM_POSE, HandOutput
from t2g_core.hand.limits import LIMIT_TOLERANCE

# (3, 9): k @ _CROSS is the row-major cross-product matrix [k]x of each row k
_CROSS = torch.zeros(3, 9)
for _i, _j, _sign in ((2, 1, -1.0), (1, 2, 1.0), (2, 3, 1.0), (0, 5, -1.0), (1, 6, -1.0), (0, 7, 1.0)):
    _CROSS[_i, _j] = _sign


@dataclass(frozen=True)
class SubsetOutput:
    """A posed subset: vertices (B, S, 3) m and unit skin normals (B, S, 3) in ``VertexSubset.ids``
    order, and the full model's joints (B, 21, 3) m."""

    vertices: torch.Tensor
    normals: torch.Tensor
    joints: torch.Tensor

    def as_hand_output(self) -> HandOutput:
        """A HandOutput with the subset as vertices (enough for the joint-based hand losses)."""
        return HandOutput(vertices=self.vertices, joints=self.joints)


def spread_vertex_ids(hand, num: int = 600) -> torch.Tensor:
    """(S,) sorted vertex ids: every fingertip vertex and tip anchor, then farthest-point fill to ``num``."""
    rest = hand.layer.v_template.detach().cpu().numpy().astype(np.float64)
    must = [hand.tip_anchor_ids.cpu().numpy()] + [v.cpu().numpy() for v in hand.tip_vertex_ids.values()]
    chosen = np.unique(np.concatenate(must))
    dist = np.min(np.linalg.norm(rest[:, None] - rest[chosen][None], axis=-1), axis=1)
    picks = [chosen]
    for _ in range(max(0, num - len(chosen))):  # loop over picks, vectorised over vertices
        i = int(np.argmax(dist))
        picks.append(np.array([i]))
        dist = np.minimum(dist, np.linalg.norm(rest - rest[i], axis=1))
    return torch.as_tensor(np.unique(np.concatenate(picks)), dtype=torch.long)


def rodrigues(rot_vecs: torch.Tensor) -> tuple[torch.Tensor, tuple[torch.Tensor, ...]]:
    """(N, 3) axis-angle (rad) -> (N, 3, 3) rotation matrices, and what ``rodrigues_backward`` needs.

    smplx's ``batch_rodrigues`` formula: with a = r + 1e-8, theta = |a|, K = [r / theta]x,
    R = I + sin(theta) K + (1 - cos(theta)) K^2.
    """
    plus = rot_vecs + 1e-8
    angle = plus.norm(dim=1, keepdim=True)                                  # (N, 1)
    k = ((rot_vecs / angle) @ _CROSS.to(rot_vecs)).view(-1, 3, 3)
    k2 = k @ k
    sin, cos = angle.sin().unsqueeze(-1), angle.cos().unsqueeze(-1)         # (N, 1, 1)
    eye = torch.eye(3, dtype=rot_vecs.dtype, device=rot_vecs.device)
    return torch.addcmul(eye + sin * k, 1.0 - cos, k2), (rot_vecs, plus, angle, k, k2, sin, cos)


def rodrigues_backward(grad: torch.Tensor, saved: tuple[torch.Tensor, ...]) -> torch.Tensor:
    """Gradient (N, 3) in the axis-angle vectors from the gradient (N, 3, 3) in ``rodrigues``' matrices."""
    r, plus, angle, k, k2, sin, cos = saved
    kt = k.transpose(1, 2)
    h = sin * grad + (1.0 - cos) * (grad @ kt + kt @ grad)                   # dL/dK
    g_dir = (h - h.transpose(1, 2)).reshape(-1, 9)[:, [7, 2, 3]]           # dL/d(r / theta), via K = [.]x
    g_angle = (cos * (grad * k) + sin * (grad * k2)).sum((1, 2)).unsqueeze(1)  # through sin and cos
    g_angle = g_angle - (g_dir * r).sum(1, keepdim=True) / angle.square()      # through r / theta
    return g_dir / angle + g_angle * plus / angle


def chain_order(parents) -> tuple[list[int], int]:
    """Joints of a kinematic tree made of a root and equally long chains (MANO's: 5 chains of 3), level by
    level: the root, the first joint of every chain, then the second, ...; and the number of chains.

    In that order level k + 1's i-th joint is the child of level k's i-th joint, so a whole level
    is one batched product. Other trees raise ValueError.
    """
    parents = [int(p) for p in parents]
    if not parents or parents[0] != -1 or any(not 0 <= p < c for c, p in enumerate(parents) if c):
        raise ValueError(f"joint 0 must be the root and parents must come before children, got {parents}")
    children = [[c for c in range(len(parents)) if parents[c] == j] for j in range(len(parents))]
    order, level = [0], children[0]
    while level:
        order += level
        if any(len(children[j]) > 1 for j in level):
            raise ValueError("only the root may branch: the tree must be a root with chains")
        nxt = [c for j in level for c in children[j]]
        if nxt and len(nxt) != len(level):
            raise ValueError("the chains of the kinematic tree must all have the same length")
        level = nxt
    return order, len(children[0])


class _Skin(torch.autograd.Function):
    """pose (B, 48), betas (B, NB), transl (B, 3), root (B, 3, 3) or None -> vertices (B, 3, S),
    joints (B, 21, 3) and unnormalised skin normals (B, 3, S) of a VertexSubset, as one node
    with a written-out backward pass. ``root`` replaces the global rotation of ``pose[:, :3]``
    (an optimiser that composes rotations as matrices); normals are the rest normals turned
    by each vertex's blended rotation.

    smplx skins with A_j = G_j T(-j_j), G_j the joint's world transform. These compose directly:
    A_j = A_parent M_j with M_j = [r_j | j_j - r_j j_j], so the chain is one batched 4 x 4 product
    per tree level, and the posed joint is A_j j_j. Per-joint tensors are joint-major, (J, B, ...),
    in ``chain_order``, so that a level is a contiguous (chains * B, 4, 4) block.
    """

    @staticmethod
    def forward(ctx, pose, betas, transl, root, sub):
        b, nj, ns, nc = pose.shape[0], sub.order.shape[0], sub.v_template.shape[1], sub.chains
        full_pose = pose if sub.pose_mean is None else pose + sub.pose_mean
        axis_angle = full_pose.view(b, nj, 3).transpose(0, 1).index_select(0, sub.order)   # (J, B, 3)
        rot, saved_rot = rodrigues(axis_angle.reshape(-1, 3))
        rot = rot.view(nj, b, 3, 3)
        if root is not None:  # level order starts at the root
            rot = torch.cat([root.unsqueeze(0), rot[1:]])
        v = sub.v_template + (betas @ sub.shapedirs).view(b, 3, ns)                 # shaped rest vertices
        joints = (sub.j_template + (betas @ sub.j_dirs).view(b, nj, 3)).transpose(0, 1).contiguous()  # (J, B, 3)
        if sub.posedirs is not None:
            flat = (rot.index_select(0, sub.unorder)[1:] - torch.eye(3, dtype=rot.dtype, device=rot.device))
            v = v + (flat.transpose(0, 1).reshape(b, -1) @ sub.posedirs).view(b, 3, ns)
        local = torch.cat([rot, (joints - (rot @ joints.unsqueeze(-1)).squeeze(-1)).unsqueeze(-1)], -1)
        local = torch.cat([local, sub.bottom.expand(nj, b, 1, 4)], -2)                  # M_j, (J, B, 4, 4)
        chain = [local[0].expand(nc, b, 4, 4).reshape(-1, 4, 4)]  # the root, once per chain
        for s in range(1, nj, nc):
            chain.append(torch.bmm(chain[-1], local[s:s + nc].reshape(-1, 4, 4)))
        world = torch.cat([local[:1]] + [c.view(nc, b, 4, 4) for c in chain[1:]])       # A_j, (J, B, 4, 4)
        skin = world[:, :, :3]                                                           # (J, B, 3, 4)
        blend = (skin.reshape(nj, b * 12).T @ sub.weights_t).view(b, 3, 4, ns)
        homo = F.pad(v, (0, 0, 0, 1), value=1.0)                                        # (B, 4, S)
        verts = (blend * homo.unsqueeze(1)).sum(2) + transl.unsqueeze(-1)
        normals = (blend[:, :, :3] * sub.rest_normals).sum(2)                            # (B, 3, S)
        posed = (skin[..., :3] @ joints.unsqueeze(-1)).squeeze(-1) + skin[..., 3]         # (J, B, 3)
        posed = posed.index_select(0, sub.unorder).transpose(0, 1) + transl.unsqueeze(1)
        ctx.save_for_backward(rot, joints, local, world, blend, homo, *saved_rot)
        ctx.sub, ctx.has_root = sub, root is not None
        return verts, torch.cat([posed, verts[:, :, sub.anchors].transpose(1, 2)], 1), normals

    @staticmethod
    @torch.autograd.function.once_differentiable
    def backward(ctx, g_verts, g_joints, g_normals):
        rot, joints, local, world, blend, homo, *saved_rot = ctx.saved_tensors
        sub = ctx.sub
        nj, b, ns, nc = rot.shape[0], rot.shape[1], homo.shape[-1], sub.chains
        g_verts = g_verts.index_add(2, sub.anchors, g_joints[:, nj:].transpose(1, 2))  # anchors are vertices
        g_posed = g_joints[:, :nj].transpose(0, 1).index_select(0, sub.order)          # (J, B, 3)
        g_transl = g_verts.sum(-1) + g_posed.sum(0)
        g_blend = g_verts.unsqueeze(2) * homo.unsqueeze(1)                               # (B, 3, 4, S)
        if g_normals is not None:
            g_blend[:, :, :3] += g_normals.unsqueeze(2) * sub.rest_normals
        g_skin = (sub.weights_t @ g_blend.reshape(b * 12, ns).T).view(nj, b, 3, 4)
        g_v = (blend[:, :, :3] * g_verts.unsqueeze(2)).sum(1)                            # (B, 3, S)
        # posed = R j + t of A_j
        g_skin = g_skin + torch.cat([g_posed.unsqueeze(-1) * joints.unsqueeze(-2), g_posed.unsqueeze(-1)], -1)
        g_j = (world[:, :, :3, :3].transpose(-1, -2) @ g_posed.unsqueeze(-1)).squeeze(-1)
        g_world = F.pad(g_skin, (0, 0, 0, 1))                                            # (J, B, 4, 4)
        g_local = torch.empty_like(local)
        for s in range(nj - nc, 0, -nc):  # leaves first: a level's gradient is complete
            g = g_world[s:s + nc].reshape(-1, 4, 4)
            m = local[s:s + nc].reshape(-1, 4, 4)
            if s == 1:  # parents: the root, shared by the chains
                g_local[1:1 + nc] = (world[0].transpose(-1, -2) @ g.view(nc, b, 4, 4))
                g_world[0] += torch.bmm(g, m.transpose(1, 2)).view(nc, b, 4, 4).sum(0)
            else:
                g_local[s:s + nc] = torch.bmm(world[s - nc:s].reshape(-1, 4, 4).transpose(1, 2), g).view(nc, b, 4, 4)
                g_world[s - nc:s] += torch.bmm(g, m.transpose(1, 2)).view(nc, b, 4, 4)
        g_local[0] = g_world[0]
        # M_j = [r | j - r j]
        g_m = g_local[..., :3, 3]
        g_rot = g_local[..., :3, :3] - g_m.unsqueeze(-1) * joints.unsqueeze(-2)          # (J, B, 3, 3)
        g_j = g_j + g_m - (rot.transpose(-1, -2) @ g_m.unsqueeze(-1)).squeeze(-1)
        if sub.posedirs is not None:
            g_flat = (g_v.reshape(b, -1) @ sub.posedirs.T).view(b, nj - 1, 3, 3).transpose(0, 1)
            g_rot = g_rot + F.pad(g_flat, (0, 0, 0, 0, 0, 0, 1, 0)).index_select(0, sub.order)
        g_root = None
        if ctx.has_root:
            g_root = g_rot[0].clone()
            g_rot[0] = 0.0  # the pose's own global rotation was not used
        g_pose = rodrigues_backward(g_rot.reshape(-1, 3, 3), saved_rot).view(nj, b, 3)
        g_pose = g_pose.index_select(0, sub.unorder).transpose(0, 1).reshape(b, -1)
        g_betas = g_v.reshape(b, -1) @ sub.shapedirs.T + g_j.transpose(0, 1).reshape(b, -1) @ sub.j_dirs.T
        return g_pose, g_betas, g_transl, g_root, None


class _Limits(torch.autograd.Function):
    """pose (B, 48) -> (B,) squared excess (rad^2) of the anatomical angles beyond limits + tolerance.

    The angles are one matmul of the pose (``to_angles`` (48, 45)); the limits are (45,) flat.
    """

    @staticmethod
    def forward(ctx, pose, to_angles, lower, upper):
        a = pose @ to_angles
        over = (a - upper).clamp_min(0.0) - (lower - a).clamp_min(0.0)  # signed; one side at a time
        ctx.save_for_backward(over, to_angles)
        return over.square().sum(1)

    @staticmethod
    @torch.autograd.function.once_differentiable
    def backward(ctx, grad):
        over, to_angles = ctx.saved_tensors
        return (over * (2.0 * grad.unsqueeze(1))) @ to_angles.T, None, None, None


class _SelfCollision(torch.autograd.Function):
    """joints (B, 21, 3) -> (B,) summed squared overlap (m^2) of the sphere pairs; pair_diff (21, P) maps
    the joints to the pairs' centre differences, reach (P,) sums their radii."""

    @staticmethod
    def forward(ctx, joints, pair_diff, reach):
        diff = joints.transpose(1, 2) @ pair_diff                  # (B, 3, P)
        dist = (diff.square().sum(1) + 1e-12).sqrt()               # eps as collision.py: finite at 0
        depth = (reach - dist).clamp_min(0.0)
        ctx.save_for_backward(diff, dist, depth, pair_diff)
        return depth.square().sum(1)

    @staticmethod
    @torch.autograd.function.once_differentiable
    def backward(ctx, grad):
        diff, dist, depth, pair_diff = ctx.saved_tensors
        coef = depth * (-2.0 * grad.unsqueeze(1)) / dist           # dL/d dist, per unit of diff
        return (diff * coef.unsqueeze(1) @ pair_diff.T).transpose(1, 2), None, None


class VertexSubset(torch.nn.Module):
    """A hand that skins only ``ids`` of ``hand``'s vertices; same forward signature and joints.

    ``forward`` returns HandOutput with vertices (B, S, 3) (rows follow ``ids``;
    a view of a coordinate-major (B, 3, S) tensor) and the full model's 21
    joints. ``tip_vertex_ids`` index into the subset. ``limit_loss`` and
    ``self_collision_loss`` equal the full model's. Differentiable to first order.
    """

    def __init__(self, hand, ids: torch.Tensor) -> None:
        super().__init__()
        self.hand = hand
        layer = hand.layer
        dev = layer.v_template.device
        ids = torch.as_tensor(ids, dtype=torch.long, device=dev)
        self.register_buffer("ids", ids)
        nv, nb, nj = layer.v_template.shape[0], NUM_BETAS, layer.J_regressor.shape[0]
        order, self.chains = chain_order(layer.parents.tolist())
        self.register_buffer("order", torch.as_tensor(order, device=dev))
        self.register_buffer("unorder", torch.argsort(self.order))
        shapedirs = layer.shapedirs[:, :, :nb]
        # coordinate-major (3, S) template and (NB, 3 * S) shape directions: blend shapes are one matmul
        self.register_buffer("v_template", layer.v_template[ids].T.contiguous())
        self.register_buffer("shapedirs", shapedirs[ids].permute(2, 1, 0).reshape(nb, -1))
        # rest joints in level order, as template (J, 3) + betas @ (NB, J * 3)
        self.register_buffer("j_template", (layer.J_regressor @ layer.v_template)[self.order])
        self.register_buffer("j_dirs", torch.einsum("jv,vkl->ljk", layer.J_regressor, shapedirs)[:, self.order]
                             .reshape(nb, -1))
        self.register_buffer("bottom", torch.tensor([0.0, 0.0, 0.0, 1.0], device=dev))  # homogeneous row
        posedirs = layer.posedirs.reshape(-1, nv, 3)[:, ids].transpose(1, 2).reshape(layer.posedirs.shape[0], -1)
        self.register_buffer("posedirs", posedirs if bool(posedirs.any()) else None)  # None: no correctives
        self.register_buffer("pose_mean", layer.pose_mean if bool(layer.pose_mean.any()) else None)
        self.register_buffer("weights_t", layer.lbs_weights[ids][:, self.order].T.contiguous())       # (J, S)
        where = torch.full((nv,), -1, dtype=torch.long, device=dev)
        where[ids] = torch.arange(len(ids), device=dev)
        self.register_buffer("where", where)
        with torch.no_grad():
            rest = hand(torch.zeros(1, NUM_POSE, device=dev)).vertices[0].cpu().numpy().astype(np.float64)
        normals = trimesh.Trimesh(rest, hand.faces_np, process=False).vertex_normals[ids.cpu().numpy()]
        self.register_buffer("rest_normals", torch.as_tensor(normals.T, dtype=torch.float32, device=dev).contiguous())
        self.register_buffer("anchors", where[hand.tip_anchor_ids])
        self._tips = {n: where[v] for n, v in hand.tip_vertex_ids.items()}
        if (self.anchors < 0).any() or any((t < 0).any() for t in self._tips.values()):
            raise ValueError("the subset must contain every fingertip vertex and tip anchor")
        # limits: anatomical angles a_j = pose_j @ frames_j^T of joints 1..15, as one (48, 45) matmul
        to_angles = torch.zeros(3 + 3 * (nj - 1), 3 * (nj - 1), device=dev)
        to_angles[3:] = torch.block_diag(*hand.frames.transpose(1, 2))
        self.register_buffer("to_angles", to_angles)
        self.register_buffer("angle_lower", hand.limit_lower.reshape(-1) - LIMIT_TOLERANCE)
        self.register_buffer("angle_upper", hand.limit_upper.reshape(-1) + LIMIT_TOLERANCE)
        # self-collision: sphere centres are fixed blends of two joints, so each pair's centre
        # difference is one row of a (21, P) matrix applied to the joints
        k = hand.proxy_start.shape[0]
        blend = torch.zeros(k, NUM_JOINTS, device=dev)
        rows = torch.arange(k, device=dev)
        blend[rows, hand.proxy_start] += 1.0 - hand.proxy_fraction
        blend[rows, hand.proxy_end] += hand.proxy_fraction
        pairs = hand.proxy_pairs
        self.register_buffer("pair_diff", (blend[pairs[:, 0]] - blend[pairs[:, 1]]).T.contiguous())
        self.register_buffer("pair_reach", hand.proxy_radius[pairs[:, 0]] + hand.proxy_radius[pairs[:, 1]])

    @property
    def tip_vertex_ids(self) -> dict[str, torch.Tensor]:
        return {n: self._tips[n].to(self.ids.device) for n in FINGERS}

    def forward(self, pose: torch.Tensor, betas: torch.Tensor | None = None,
                transl: torch.Tensor | None = None) -> HandOutput:
        """pose (B, 48) rad, betas (B, 10), transl (B, 3) m -> subset vertices (B, S, 3), joints (B, 21, 3)."""
        b = pose.shape[0]
        betas = pose.new_zeros(b, NUM_BETAS) if betas is None else betas
        transl = pose.new_zeros(b, 3) if transl is None else transl
        verts, joints, _ = _Skin.apply(pose, betas, transl, None, self)
        return HandOutput(vertices=verts.transpose(1, 2), joints=joints)

    def posed(self, pose: torch.Tensor, betas: torch.Tensor, transl: torch.Tensor,
              root: torch.Tensor | None = None) -> SubsetOutput:
        """Vertices, unit skin normals and joints; ``root`` (B, 3, 3) replaces ``pose[:, :3]``'s
        global rotation (about the root joint, as the pose's own would turn)."""
        verts, joints, normals = _Skin.apply(pose, betas, transl, root, self)
        return SubsetOutput(verts.transpose(1, 2), F.normalize(normals, dim=1).transpose(1, 2), joints)

    def rows(self, vertex_ids) -> torch.Tensor:
        """(N,) rows of this subset holding the hand vertices ``vertex_ids``; ValueError if one is absent."""
        rows = self.where[torch.as_tensor(np.asarray(vertex_ids).reshape(-1), dtype=torch.long, device=self.where.device)]
        if (rows < 0).any():
            raise ValueError("some vertices are not in the subset")
        return rows

    def root_joint(self, betas: torch.Tensor) -> torch.Tensor:
        """(B, 3) m the rest position of the root joint for shapes ``betas`` (B, 10)."""
        return self.j_template[0] + betas @ self.j_dirs[:, :3]

    def limit_loss(self, pose: torch.Tensor) -> torch.Tensor:
        """(B,) the hand's ``limit_loss`` (rad^2)."""
        return _Limits.apply(pose, self.to_angles, self.angle_lower, self.angle_upper)

    def self_collision_loss(self, output: HandOutput) -> torch.Tensor:
        """(B,) the hand's ``self_collision_loss`` (m^2)."""
        return _SelfCollision.apply(output.joints, self.pair_diff, self.pair_reach)
