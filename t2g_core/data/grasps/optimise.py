"""Batched gradient descent of the grasp energy over the hands of one object.

Each hand's variables are a rotation increment (axis-angle, applied in the
object frame about the hand's grasp centre), a translation increment of that
centre (m) and its synergy vector (rad). The hand is posed by the
vertex-subset forward pass with the rotation as the root of its skinning
chain, so ``x = R (x_local - c) + p``. Adam with per-group step sizes
decaying linearly to a tenth; after each step the synergy vector is
projected into the joint limits. The contact offset shrinks from
``offset_start`` to minus each hand's press depth (its type's ``press``)
over the first ``settle`` share of the steps (coarse to fine): contacts end
a few millimetres into the surface, which a penetration-based physics test
needs to feel any grip. At ``restart_at`` of the run, hands whose palm has
sunk deep into the object restart from a fresh approach (a palm inside
cannot be pulled out again).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import torch
from scipy.spatial.transform import Rotation
from smplx.lbs import batch_rodrigues

from t2g_core.data.grasps.energy import BatchSpec, EnergyWeights, grasp_energy
from t2g_core.data.grasps.scene import HandKit, ObjectScene
from t2g_core.data.grasps.synergy import synergy_to_angles
from t2g_core.hand.subset import SubsetOutput

NEAR_POINTS = 192  # object points per hand for the inside test, refreshed every REFRESH steps
REFRESH = 10
DEEP_PALM_M = 0.005


@dataclass
class HandState:
    """Rigid placement and posture of B hands: rot (B, 3, 3), centre (B, 3) m in the hand's
    own frame (the pivot), position (B, 3) m of that pivot in the object frame,
    q (B, 17) rad, betas (B, 10)."""

    rot: torch.Tensor
    centre: torch.Tensor
    position: torch.Tensor
    q: torch.Tensor
    betas: torch.Tensor

    def rows(self, idx: torch.Tensor) -> "HandState":
        return HandState(self.rot[idx], self.centre[idx], self.position[idx], self.q[idx], self.betas[idx])

    def set_rows(self, idx: torch.Tensor, other: "HandState") -> None:
        for name in ("rot", "centre", "position", "q", "betas"):
            getattr(self, name)[idx] = getattr(other, name)


@dataclass(frozen=True)
class SearchConfig:
    """Steps and step sizes (per step: m, rad, rad) of the ground-truth grasp search (not the
    pipeline's contact optimisation, ``t2g_core.optim.OptimConfig``)."""

    iterations: int = 100
    lr_position: float = 0.002
    lr_rotation: float = 0.02
    lr_q: float = 0.03
    offset_start: float = 0.01
    settle: float = 0.6
    restart_at: float = 0.25
    weights: EnergyWeights = field(default_factory=EnergyWeights)


def pose_local(kit: HandKit, q: torch.Tensor, betas: torch.Tensor) -> SubsetOutput:
    """The hand subset in the hand's own frame (no global rotation, no translation)."""
    angles = synergy_to_angles(q)
    pose = kit.hand.anatomical_to_pose(angles)
    return kit.subset.posed(pose, betas, torch.zeros_like(betas[:, :3]))


def root_joint(kit: HandKit, betas: torch.Tensor) -> torch.Tensor:
    """(B, 3) the root joint J0 in the hand's own frame (it depends on the shape only)."""
    return kit.subset.root_joint(betas)


def pose_world(kit: HandKit, q: torch.Tensor, betas: torch.Tensor, rot: torch.Tensor, centre: torch.Tensor,
               position: torch.Tensor) -> SubsetOutput:
    """The hand subset moved rigidly, x = rot (x_local - centre) + position: the rotation
    goes in as the root of the skinning chain (about J0), the rest is a translation."""
    pose = kit.hand.anatomical_to_pose(synergy_to_angles(q))
    j0 = root_joint(kit, betas)
    transl = torch.einsum("bij,bj->bi", rot, j0 - centre) + position - j0
    return kit.subset.posed(pose, betas, transl, root=rot)


def place(local: SubsetOutput, rot: torch.Tensor, centre: torch.Tensor, position: torch.Tensor) -> SubsetOutput:
    """Move a posed subset rigidly: x = rot (x - centre) + position (all batched)."""
    def move(x: torch.Tensor) -> torch.Tensor:
        return torch.einsum("bij,bnj->bni", rot, x - centre[:, None]) + position[:, None]

    normals = torch.einsum("bij,bnj->bni", rot, local.normals)
    return SubsetOutput(move(local.vertices), normals, move(local.joints))


def _near_points(scene: ObjectScene, world: SubsetOutput) -> torch.Tensor:
    """(B, M, 3) the object points nearest each hand's palm and digit centre."""
    centre = world.joints.mean(dim=1)  # (B, 3)
    d = torch.cdist(centre[:, None], scene.points[None].expand(len(centre), -1, -1))[:, 0]
    idx = d.topk(min(NEAR_POINTS, scene.points.shape[0]), largest=False).indices
    return scene.points[idx]


def optimise(kit: HandKit, scene: ObjectScene, spec: BatchSpec, state: HandState, cfg: SearchConfig,
             restart: Callable[[torch.Tensor], HandState] | None = None) -> tuple[HandState, dict[str, torch.Tensor]]:
    """Run the optimiser; returns the final states and the final energy terms (B,) (no grad).

    restart(idx) returns fresh initial states for hands ``idx`` (long tensor).
    """
    state = HandState(*(t.clone() for t in (state.rot, state.centre, state.position, state.q, state.betas)))
    omega = torch.zeros_like(state.position, requires_grad=True)
    shift = torch.zeros_like(state.position, requires_grad=True)
    q = state.q.clone().requires_grad_(True)
    opt = torch.optim.Adam([
        {"params": [shift], "lr": cfg.lr_position},
        {"params": [omega], "lr": cfg.lr_rotation},
        {"params": [q], "lr": cfg.lr_q},
    ])
    base_lr = [g["lr"] for g in opt.param_groups]
    near = None
    n = cfg.iterations
    for step in range(n):
        frac = step / max(n - 1, 1)
        for g, lr in zip(opt.param_groups, base_lr):
            g["lr"] = lr * (1.0 - 0.9 * frac)
        offset = -spec.press + (cfg.offset_start + spec.press) * max(0.0, 1.0 - frac / cfg.settle)
        rot = batch_rodrigues(omega) @ state.rot
        world = pose_world(kit, q, state.betas, rot, state.centre, state.position + shift)
        if near is None or step % REFRESH == 0:
            near = _near_points(scene, world).detach()
        terms = grasp_energy(kit, scene, spec, world, q, near, offset, cfg.weights)
        opt.zero_grad(set_to_none=True)
        terms["total"].sum().backward()
        opt.step()
        with torch.no_grad():
            q.copy_(torch.maximum(torch.minimum(q, kit.q_upper), kit.q_lower))
            if restart is not None and step == int(cfg.restart_at * n):
                palm = kit.palm_spheres(world.joints).mean(dim=1)
                deep = torch.nonzero(scene.sdf.query(palm) < -DEEP_PALM_M).flatten()
                if len(deep):
                    fresh = restart(deep)
                    state.set_rows(deep, fresh)
                    omega[deep] = 0.0
                    shift[deep] = 0.0
                    q[deep] = fresh.q
                    for p in (shift, omega, q):  # forget their Adam moments
                        st = opt.state[p]
                        st["exp_avg"][deep] = 0.0
                        st["exp_avg_sq"][deep] = 0.0
                    near = None
    with torch.no_grad():
        rot = batch_rodrigues(omega) @ state.rot
        final = HandState(rot, state.centre, state.position + shift, q.detach().clone(), state.betas)
        world = pose_world(kit, final.q, final.betas, rot, final.centre, final.position)
        terms = grasp_energy(kit, scene, spec, world, final.q, _near_points(scene, world), -spec.press,
                             cfg.weights)
    return final, {k: v.detach() for k, v in terms.items()}


def mano_parameters(kit: HandKit, state: HandState) -> tuple[torch.Tensor, torch.Tensor]:
    """The hand model's own pose (B, 48) and transl (B, 3) m that reproduce ``state``.

    The model turns the hand about its root joint J0 and then adds transl, so
    ``R (x - J0) + J0 + t = R (x - c) + p`` gives ``t = R (J0 - c) + p - J0``.
    """
    with torch.no_grad():
        root = root_joint(kit, state.betas)
        rotvec = torch.as_tensor(Rotation.from_matrix(state.rot.double().numpy()).as_rotvec(), dtype=torch.float32)
        pose = kit.hand.anatomical_to_pose(synergy_to_angles(state.q), rotvec)
        transl = torch.einsum("bij,bj->bi", state.rot, root - state.centre) + state.position - root
    return pose, transl
