"""Text-guided contact optimisation (paper section 3.3, eqs. 5-8), batched over grasps.

Energy per grasp (all distances in metres):
- contact: for each finger in contact, the distance of its closest tip vertex
  to the object. The variants differ in which fingers and which surface:
  ``global`` pulls all five fingers to the nearest surface; ``finger``
  (finger perception) only the fingers the generated finger-use vector marks;
  ``finger_part`` (finger + part perception) weights the named part's surface
  by ``lambda_part`` and the rest by ``lambda_rest`` (``lambda_rest`` <
  ``lambda_part``, so fingers settle on the part the prompt names);
- penetration: squared depth of hand vertices inside the object field;
- joint limits and self-collision from the hand model.
Adamax over pose, shape and translation with their own learning rates (the
paper's 1e-2, 1e-5, 1e-4).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import torch

from t2g_core.hand.base import FINGERS
from t2g_core.optim.object_field import PART, SDF, ObjectField

OPT_MODES = ("none", "global", "finger", "finger_part")


@dataclass(frozen=True)
class OptimConfig:
    """Options of the contact optimisation (defaults follow the paper where it says)."""

    mode: str = "finger_part"
    iterations: int = 200
    lr_pose: float = 1e-2
    lr_betas: float = 1e-5
    lr_transl: float = 1e-4
    lambda_part: float = 1.0
    lambda_rest: float = 0.3
    w_contact: float = 50.0
    w_penetration: float = 10000.0
    w_limit: float = 1.0
    w_self: float = 100.0
    w_prior: float = 0.05  # keeps the pose near the network's proposal

    def __post_init__(self) -> None:
        if self.mode not in OPT_MODES:
            raise ValueError(f"mode must be one of {OPT_MODES}, got {self.mode!r}")
        if self.iterations < 0:
            raise ValueError("iterations must be >= 0")


@dataclass
class OptimResult:
    """Optimised parameters (G, 48), (G, 10), (G, 3) and the final energy terms (G,)."""

    pose: torch.Tensor
    betas: torch.Tensor
    transl: torch.Tensor
    losses: dict[str, torch.Tensor] = field(default_factory=dict)


def tip_index(hand) -> torch.Tensor:
    """(5, K) vertex ids of each finger's tip set (FINGERS order), short sets padded with their first id.

    One gather then serves all fingers; the padding repeats a member, so a min over a row is unchanged.
    """
    tips = [hand.tip_vertex_ids[name] for name in FINGERS]
    k = max(len(t) for t in tips)
    return torch.stack([torch.cat([t, t[:1].expand(k - len(t))]) for t in tips])


def energy(hand, pose, betas, transl, fingers, obj: ObjectField, cfg: OptimConfig, pose0,
           tips: torch.Tensor | None = None) -> dict[str, torch.Tensor]:
    """Energy terms (G,) of grasps; ``fingers`` (G, 5) in {0, 1} marks the fingers to put in contact.

    Terms: contact (m), penetration (m^2), limit (rad^2), self_collision (m^2), prior (rad^2) and
    max_depth (m, detached). ``tips``: ``tip_index(hand)``, when the caller keeps it across calls.
    """
    outp = hand(pose, betas, transl)
    tips = tip_index(hand) if tips is None else tips
    use = torch.ones_like(fingers) if cfg.mode == "global" else fingers
    weight = use / use.sum(1, keepdim=True).clamp(min=1.0)  # mean over the fingers in use
    contact, penetration, max_depth = _SurfaceTerms.apply(outp.vertices.movedim(-1, 0), obj, tips, weight, cfg)
    return {
        "contact": contact,
        "penetration": penetration,
        "limit": hand.limit_loss(pose),
        "self_collision": hand.self_collision_loss(outp),
        "prior": (pose[:, 3:] - pose0[:, 3:]).square().sum(1),
        "max_depth": max_depth,
    }


class _SurfaceTerms(torch.autograd.Function):
    """Contact and penetration terms from one field lookup, with a written-out backward pass.

    xyz (3, G, V) hand vertices (coordinate first), tips (5, K) vertex ids, weight (G, 5) of each
    finger's tip distance -> contact (G,) m (weighted closest-tip distances), penetration (G,) m^2
    (squared depths summed over the vertices), max_depth (G,) m (not differentiated).
    Gradients equal autograd's through ``ObjectField.query`` (tests/perf_checks).
    """

    @staticmethod
    def forward(ctx, xyz, obj: ObjectField, tips, weight, cfg: OptimConfig):
        vals, grads = obj.values_and_gradients(xyz, (SDF, PART), gradient=ctx.needs_input_grad[0])  # (2, G, V)
        g, k = xyz.shape[1], tips.shape[1]
        at = vals.index_select(2, tips.reshape(-1)).view(2, g, 5, k)    # sdf and d_part at the tip sets
        part = cfg.mode == "finger_part"
        # Strong pull to the named part, weak pull to any surface (a finger on the
        # wrong part still counts for a little contact).
        d = cfg.lambda_part * at[1] + cfg.lambda_rest * at[0].abs() if part else at[0].abs()
        tip_dist, pick = d.min(dim=-1)                                   # (G, 5), closest tip vertex
        depth = (-vals[0]).clamp_min(0.0)                                # (G, V)
        ctx.save_for_backward(grads, depth, tips, pick, at[0].gather(-1, pick.unsqueeze(-1)).squeeze(-1).sign(),
                              weight)
        ctx.part, ctx.lambdas = part, (cfg.lambda_part, cfg.lambda_rest)
        return (tip_dist * weight).sum(1), depth.square().sum(1), depth.amax(1)

    @staticmethod
    @torch.autograd.function.once_differentiable
    def backward(ctx, g_contact, g_penetration, _g_depth):
        grads, depth, tips, pick, sign, weight = ctx.saved_tensors
        g_vals = torch.zeros(2, *depth.shape, dtype=depth.dtype, device=depth.device)
        g_vals[0] = depth * (-2.0 * g_penetration.unsqueeze(1))
        g_tip = weight * g_contact.unsqueeze(1)                           # (G, 5)
        vertex = tips.expand(depth.shape[0], -1, -1).gather(-1, pick.unsqueeze(-1)).squeeze(-1)  # (G, 5)
        lambda_part, lambda_rest = ctx.lambdas
        if ctx.part:
            g_vals[1].scatter_add_(1, vertex, lambda_part * g_tip)
            g_vals[0].scatter_add_(1, vertex, lambda_rest * sign * g_tip)
        else:
            g_vals[0].scatter_add_(1, vertex, sign * g_tip)
        return (g_vals.unsqueeze(1) * grads).sum(0), None, None, None, None


def optimise_grasps(
    hand,
    pose: torch.Tensor,
    betas: torch.Tensor,
    transl: torch.Tensor,
    fingers: torch.Tensor,
    obj: ObjectField,
    cfg: OptimConfig = OptimConfig(),
) -> OptimResult:
    """Refine G coarse grasps (pose (G,48), betas (G,10), transl (G,3) m) on an object field.

    ``fingers`` (G, 5) is the finger-use vector of the generator (thumb..little).
    Returns new tensors; the inputs are not modified. ``mode="none"`` returns them unchanged.
    """
    fingers = fingers.to(pose.dtype)
    tips = tip_index(hand)
    pose0 = pose.detach().clone()
    p = pose.detach().clone().requires_grad_(True)
    b = betas.detach().clone().requires_grad_(True)
    t = transl.detach().clone().requires_grad_(True)
    if cfg.mode == "none" or cfg.iterations == 0:
        with torch.no_grad():
            terms = energy(hand, p, b, t, fingers, obj, cfg, pose0, tips)
        return OptimResult(p.detach(), b.detach(), t.detach(), {k: v.detach() for k, v in terms.items()})
    opt = torch.optim.Adamax(
        [{"params": [p], "lr": cfg.lr_pose}, {"params": [b], "lr": cfg.lr_betas}, {"params": [t], "lr": cfg.lr_transl}]
    )
    weights = {"contact": cfg.w_contact, "penetration": cfg.w_penetration, "limit": cfg.w_limit,
               "self_collision": cfg.w_self, "prior": cfg.w_prior}
    for _ in range(cfg.iterations):
        opt.zero_grad(set_to_none=True)
        terms = energy(hand, p, b, t, fingers, obj, cfg, pose0, tips)
        # Sum over grasps: each grasp's gradient is independent of the others.
        total = sum(weights[k] * terms[k].sum() for k in weights)
        total.backward()
        opt.step()
    with torch.no_grad():
        terms = energy(hand, p, b, t, fingers, obj, cfg, pose0, tips)
    return OptimResult(p.detach(), b.detach(), t.detach(), {k: v.detach() for k, v in terms.items()})
