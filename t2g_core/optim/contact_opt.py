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
- others (not in the paper; 0 by default; ``finger_part`` only, the one mode
  that knows the named part): how far the skin comes within
  ``others_margin`` of the points of the object's other parts, summed over
  the vertices: on a short part between two others (a bottle's neck under
  its cap) the fingertips alone can reach the part while the rest of the
  finger holds its neighbour, and the grasp's contacts then name the neighbour;
- dorsal (not in the paper; 0 by default): how far the skin off the palmar
  side (the back of the hand, the nails, the knuckles' backs; the vertices the
  caller marks) comes within ``dorsal_margin`` of the object, summed over
  those vertices: people touch with the palm and the finger pads;
- joint limits and self-collision from the hand model;
- closure (not in the paper; 0 by default): force closure of the fingers in use.
Adamax over pose, shape and translation with their own learning rates (the
paper's 1e-2, 1e-5, 1e-4), written out over one packed (G, 61) parameter
tensor with preallocated moments (the same updates as ``torch.optim.Adamax``).
Each grasp stops on its own once its energy stops falling (``tolerance``):
the batch is compacted to the grasps still moving, so converged grasps cost
nothing more.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import torch

from t2g_core.hand.base import FINGERS
from t2g_core.optim.object_field import PART, REST, SDF, ObjectField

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
    # Force closure of the fingers in use (0: the paper's energy, without it): squared net wrench of
    # unit inward normal forces at their tip centres, torque about their centroid per 5 cm.
    w_closure: float = 0.0
    # Skin kept off the other parts (0: the paper's energy, without it): per vertex, how far (m) it
    # comes within ``others_margin`` m of the points not on the named part (``finger_part`` only).
    w_others: float = 0.0
    others_margin: float = 0.005  # the scores' contact distance (pipeline.scoring.CONTACT_M)
    # Skin off the palmar side kept off the object (0: the paper's energy, without it): per marked
    # vertex, how far (m) it comes within ``dorsal_margin`` m of the object field's surface.
    w_dorsal: float = 0.0
    dorsal_margin: float = 0.004  # twice the ground-truth filter's 2 mm touch distance
    # A grasp stops when its energy fell by less than ``tolerance`` of itself over the last
    # ``window`` iterations (0: every grasp runs all ``iterations``, the paper's budget).
    tolerance: float = 0.0
    window: int = 10

    def __post_init__(self) -> None:
        if self.mode not in OPT_MODES:
            raise ValueError(f"mode must be one of {OPT_MODES}, got {self.mode!r}")
        if self.iterations < 0:
            raise ValueError("iterations must be >= 0")
        if not 0.0 <= self.tolerance < 1.0:
            raise ValueError(f"tolerance must lie in [0, 1), got {self.tolerance}")
        if self.window < 1:
            raise ValueError(f"window must be >= 1, got {self.window}")
        if self.w_others < 0 or self.others_margin <= 0:
            raise ValueError(f"w_others must be >= 0 and others_margin > 0, got {self.w_others}, "
                             f"{self.others_margin}")
        if not (self.w_dorsal >= 0 and self.dorsal_margin > 0):  # also refuses NaN
            raise ValueError(f"w_dorsal must be >= 0 and dorsal_margin > 0, got {self.w_dorsal}, "
                             f"{self.dorsal_margin}")

    @property
    def weights(self) -> dict[str, float]:
        """The weight of each energy term in the total (``energy``'s keys but max_depth)."""
        return {"contact": self.w_contact, "penetration": self.w_penetration, "limit": self.w_limit,
                "self_collision": self.w_self, "prior": self.w_prior, "closure": self.w_closure,
                "others": self.w_others, "dorsal": self.w_dorsal}


@dataclass
class OptimResult:
    """Optimised parameters (G, 48), (G, 10), (G, 3), the final energy terms (G,) and the
    iterations (G,) long each grasp ran before it converged or the budget ended."""

    pose: torch.Tensor
    betas: torch.Tensor
    transl: torch.Tensor
    losses: dict[str, torch.Tensor] = field(default_factory=dict)
    iterations: torch.Tensor | None = None


def tip_index(hand) -> torch.Tensor:
    """(5, K) vertex ids of each finger's tip set (FINGERS order), short sets padded with their first id.

    One gather then serves all fingers; the padding repeats a member, so a min over a row is unchanged.
    """
    tips = [hand.tip_vertex_ids[name] for name in FINGERS]
    k = max(len(t) for t in tips)
    return torch.stack([torch.cat([t, t[:1].expand(k - len(t))]) for t in tips])


def energy(hand, pose, betas, transl, fingers, obj: ObjectField, cfg: OptimConfig, pose0,
           tips: torch.Tensor | None = None, dorsal: torch.Tensor | None = None) -> dict[str, torch.Tensor]:
    """Energy terms (G,) of grasps; ``fingers`` (G, 5) in {0, 1} marks the fingers to put in contact.

    Terms: contact (m), penetration (m^2), limit (rad^2), self_collision (m^2), prior (rad^2),
    closure, others (m), dorsal (m) and max_depth (m, detached). ``tips``: ``tip_index(hand)``, when
    the caller keeps it across calls; ``dorsal`` (V,) bool: the hand's vertices off the palmar side
    (the dorsal term is zero without them or without ``cfg.w_dorsal``).
    """
    outp = hand(pose, betas, transl)
    tips = tip_index(hand) if tips is None else tips
    use = torch.ones_like(fingers) if cfg.mode == "global" else fingers
    weight = use / use.sum(1, keepdim=True).clamp(min=1.0)  # mean over the fingers in use
    dorsal = dorsal if cfg.w_dorsal > 0 else None
    contact, penetration, others, back, max_depth = _SurfaceTerms.apply(outp.vertices.movedim(-1, 0), obj, tips,
                                                                        weight, cfg, dorsal)
    return {
        "contact": contact,
        "penetration": penetration,
        "limit": hand.limit_loss(pose),
        "self_collision": hand.self_collision_loss(outp),
        "prior": (pose[:, 3:] - pose0[:, 3:]).square().sum(1),
        "closure": (closure(outp.vertices, tips, use, obj) if cfg.w_closure > 0
                    else torch.zeros_like(contact)),
        "others": others,
        "dorsal": back,
        "max_depth": max_depth,
    }


TORQUE_SCALE_M = 0.05
NORMAL_STEP_M = 0.004  # central differences about one field cell wide: smooth normals
_STEPS = torch.cat([torch.eye(3), -torch.eye(3)]) * NORMAL_STEP_M  # (6, 3)


def closure(vertices: torch.Tensor, tips: torch.Tensor, use: torch.Tensor, obj: ObjectField) -> torch.Tensor:
    """(G,) squared net wrench of unit forces along the object's inward normal at the tip centres of
    the fingers in use (use (G, 5)); vertices (G, V, 3) m. The normals are central differences of
    the field's SDF, so the term is differentiable in the tip positions."""
    pos = vertices[:, tips].mean(2)                                             # (G, 5, 3)
    probe = obj.query(pos[..., None, :] + _STEPS.to(pos), channels=(SDF,))[..., 0]  # (G, 5, 6)
    inward = -torch.nn.functional.normalize(probe[..., :3] - probe[..., 3:], dim=-1)
    act = use[..., None]
    centre = (act * pos).sum(1, keepdim=True) / act.sum(1, keepdim=True).clamp(min=1.0)
    force = (act * inward).sum(1)
    torque = (act * torch.cross(pos - centre, inward, dim=-1)).sum(1) / TORQUE_SCALE_M
    return force.square().sum(-1) + torque.square().sum(-1)


class _SurfaceTerms(torch.autograd.Function):
    """Contact, penetration, others and dorsal terms from the field's lookups, with a written-out
    backward pass.

    xyz (3, G, V) hand vertices (coordinate first), tips (5, K) vertex ids, weight (G, 5) of each
    finger's tip distance, dorsal (V,) bool or None -> contact (G,) m (weighted closest-tip
    distances), penetration (G,) m^2 (squared depths summed over the vertices), others (G,) m
    (summed closeness within the margin to the other parts; zeros unless ``cfg.w_others``), dorsal
    (G,) m (the ``dorsal`` vertices' summed closeness within ``cfg.dorsal_margin`` of the surface;
    zeros without them), max_depth (G,) m (not differentiated). The SDF
    is looked up at every vertex, the distance to the named part only at the tip sets (the one term
    that reads it), the distance to the other parts at every vertex when the others term is on.
    Gradients equal autograd's through ``ObjectField.query`` (tests/perf_checks).
    """

    @staticmethod
    def forward(ctx, xyz, obj: ObjectField, tips, weight, cfg: OptimConfig, dorsal):
        need = ctx.needs_input_grad[0]
        g, k = xyz.shape[1], tips.shape[1]
        flat = tips.reshape(-1)
        part = cfg.mode == "finger_part"
        others = part and cfg.w_others > 0
        # (C, G, V), (C, 3, G, V): sdf, and the distance to the other parts when that term is on
        values, grads = obj.values_and_gradients(xyz, (SDF, REST) if others else (SDF,), gradient=need)
        sdf, sdf_grad = values[:1], (None if grads is None else grads[:1])
        at_sdf = sdf[0].index_select(1, flat).view(g, 5, k)                       # sdf at the tip sets
        rest_grad, others_sum = None, sdf.new_zeros(g)  # off: no per-vertex work for the term
        if others:
            closeness = (cfg.others_margin - values[1]).clamp_min(0.0)            # (G, V) m
            rest_grad = None if grads is None else grads[1] * (closeness > 0)     # (3, G, V)
            others_sum = closeness.sum(1)
        part_grad = None
        if part:
            at_part, part_grad = obj.values_and_gradients(xyz.index_select(2, flat), (PART,), gradient=need)
            # Strong pull to the named part, weak pull to any surface (a finger on the
            # wrong part still counts for a little contact).
            d = cfg.lambda_part * at_part[0].view(g, 5, k) + cfg.lambda_rest * at_sdf.abs()
        else:
            d = at_sdf.abs()
        tip_dist, pick = d.min(dim=-1)                                   # (G, 5), closest tip vertex
        depth = (-sdf[0]).clamp_min(0.0)                                 # (G, V)
        sign = at_sdf.gather(-1, pick.unsqueeze(-1)).squeeze(-1).sign()
        near_back, back_sum = None, sdf.new_zeros(g)
        if dorsal is not None:
            back = (cfg.dorsal_margin - sdf[0]).clamp_min(0.0) * dorsal     # (G, V) m, zero off the back
            near_back = (back > 0).to(sdf.dtype)
            back_sum = back.sum(1)
        ctx.save_for_backward(sdf_grad, part_grad, rest_grad, depth, tips, pick, sign, weight, near_back)
        ctx.pulls = (cfg.lambda_part, cfg.lambda_rest if part else 1.0)  # weights of d_part and |sdf| in d
        return (tip_dist * weight).sum(1), depth.square().sum(1), others_sum, back_sum, depth.amax(1)

    @staticmethod
    @torch.autograd.function.once_differentiable
    def backward(ctx, g_contact, g_penetration, g_others, g_dorsal, _g_depth):
        sdf_grad, part_grad, rest_grad, depth, tips, pick, sign, weight, near_back = ctx.saved_tensors
        g_tip = weight * g_contact.unsqueeze(1)                           # (G, 5)
        vertex = tips.expand(depth.shape[0], -1, -1).gather(-1, pick.unsqueeze(-1)).squeeze(-1)  # (G, 5)
        part_pull, sdf_pull = ctx.pulls
        g_sdf = depth * (-2.0 * g_penetration.unsqueeze(1))              # (G, V)
        g_sdf.scatter_add_(1, vertex, sdf_pull * sign * g_tip)
        if near_back is not None:                                        # closeness = margin - sdf
            g_sdf -= g_dorsal.unsqueeze(1) * near_back
        out = g_sdf.unsqueeze(0) * sdf_grad[0]                           # (3, G, V)
        if rest_grad is not None:                                        # closeness = margin - d_rest
            out -= g_others.view(1, -1, 1) * rest_grad
        if part_grad is not None:
            # the part channel's gradient at each finger's picked tip row of the (G, 5 K) lookup
            row = (torch.arange(5, device=pick.device) * tips.shape[1] + pick).unsqueeze(0).expand(3, -1, -1)
            at = part_grad[0].gather(2, row)                             # (3, G, 5)
            out.scatter_add_(2, vertex.unsqueeze(0).expand(3, -1, -1), part_pull * g_tip.unsqueeze(0) * at)
        return out, None, None, None, None, None


def total_energy(terms: dict[str, torch.Tensor], cfg: OptimConfig) -> torch.Tensor:
    """(G,) weighted sum of ``energy``'s terms: what the optimiser minimises per grasp."""
    weights = cfg.weights
    stacked = torch.stack([terms[k] for k in weights], 1)                       # (G, terms)
    return stacked @ torch.tensor(list(weights.values()), dtype=stacked.dtype, device=stacked.device)


POSE, BETAS, TRANSL = slice(0, 48), slice(48, 58), slice(58, 61)  # columns of the packed parameters
ADAMAX_BETAS, ADAMAX_EPS = (0.9, 0.999), 1e-8  # torch.optim.Adamax's defaults


class _Batch:
    """The grasps still being optimised: packed parameters x (A, 61), their Adamax moments, what the
    energy needs per grasp, and ``rows`` (A,) their indices in the whole batch. Leaves p, b, t are
    views of x, so the in-place update moves them and autograd sees three plain leaves."""

    def __init__(self, x, fingers, pose0, rows):
        self.x, self.fingers, self.pose0, self.rows = x, fingers, pose0, rows
        self.exp_avg, self.exp_inf = torch.zeros_like(x), torch.zeros_like(x)
        self._leaves()

    def _leaves(self) -> None:
        self.p, self.b, self.t = (self.x[:, s].detach().requires_grad_(True) for s in (POSE, BETAS, TRANSL))

    def keep(self, mask: torch.Tensor) -> None:
        """Drop the rows where ``mask`` (A,) is False."""
        idx = mask.nonzero().squeeze(1)
        for name in ("x", "fingers", "pose0", "rows", "exp_avg", "exp_inf"):
            setattr(self, name, getattr(self, name).index_select(0, idx))
        self._leaves()

    def step(self, neg_lr: torch.Tensor, step: int) -> None:
        """One Adamax update of x from the leaves' gradients (``torch.optim.Adamax``'s arithmetic);
        neg_lr (61,) is minus each column's learning rate."""
        grad = torch.cat([self.p.grad, self.b.grad, self.t.grad], 1)
        self.p.grad = self.b.grad = self.t.grad = None
        beta1, beta2 = ADAMAX_BETAS
        self.exp_avg.lerp_(grad, 1 - beta1)
        torch.maximum(self.exp_inf.mul_(beta2), grad.abs_().add_(ADAMAX_EPS), out=self.exp_inf)
        # Adamax adds -(lr / bias_correction) * exp_avg / exp_inf; that scalar, per column, in float
        clr = (neg_lr.double() / (1 - beta1 ** step)).to(self.x.dtype)
        self.x.addcdiv_(self.exp_avg * clr, self.exp_inf)


def optimise_grasps(
    hand,
    pose: torch.Tensor,
    betas: torch.Tensor,
    transl: torch.Tensor,
    fingers: torch.Tensor,
    obj: ObjectField,
    cfg: OptimConfig = OptimConfig(),
    dorsal: torch.Tensor | None = None,
) -> OptimResult:
    """Refine G coarse grasps (pose (G,48), betas (G,10), transl (G,3) m) on an object field.

    ``fingers`` (G, 5) is the finger-use vector of the generator (thumb..little); ``dorsal`` (V,)
    bool marks the hand's vertices off the palmar side, for the dorsal term (``cfg.w_dorsal``).
    Returns new tensors; the inputs are not modified. ``mode="none"`` returns them unchanged.
    With ``cfg.tolerance`` > 0 a grasp stops when its total energy fell by less than that share
    over the last ``cfg.window`` iterations (checked every ``window`` iterations), keeping the
    parameters it had then; the others go on, up to ``cfg.iterations``.
    """
    fingers = fingers.to(pose.dtype)
    tips = tip_index(hand)
    pose0 = pose.detach().clone()
    x = torch.cat([pose.detach(), betas.detach(), transl.detach()], 1).clone()   # (G, 61)
    ran = torch.zeros(len(x), dtype=torch.long, device=x.device)
    if cfg.mode != "none" and cfg.iterations > 0:
        _descend(hand, x, fingers, pose0, obj, cfg, tips, ran, dorsal)
    p, b, t = x[:, POSE], x[:, BETAS], x[:, TRANSL]
    with torch.no_grad():
        terms = energy(hand, p, b, t, fingers, obj, cfg, pose0, tips, dorsal)
    return OptimResult(p, b, t, {k: v.detach() for k, v in terms.items()}, ran)


def _descend(hand, x, fingers, pose0, obj: ObjectField, cfg: OptimConfig, tips, ran, dorsal) -> None:
    """Adamax on x (G, 61) in place, per grasp until converged or ``cfg.iterations``; ``ran`` (G,)
    receives each grasp's iteration count."""
    batch = _Batch(x.clone(), fingers, pose0, torch.arange(len(x), device=x.device))
    neg_lr = torch.cat([torch.full((n,), -lr, dtype=torch.float64, device=x.device) for n, lr in
                        ((48, cfg.lr_pose), (10, cfg.lr_betas), (3, cfg.lr_transl))])
    reference = None  # each active grasp's energy ``window`` iterations ago
    for it in range(cfg.iterations):
        terms = energy(hand, batch.p, batch.b, batch.t, batch.fingers, obj, cfg, batch.pose0, tips, dorsal)
        total = total_energy(terms, cfg)
        moving = None
        if cfg.tolerance > 0 and it % cfg.window == 0:
            e = total.detach()
            if reference is not None:
                moving = (reference - e) > cfg.tolerance * reference
                done = ~moving
                # converged grasps keep the parameters their energy was measured at (before this step)
                x[batch.rows[done]] = batch.x[done]
                ran[batch.rows[done]] = it
            reference = e
        # Sum over grasps: each grasp's gradient is independent of the others.
        total.sum().backward()
        batch.step(neg_lr, it + 1)
        if moving is not None and not bool(moving.all()):
            if not bool(moving.any()):
                return
            batch.keep(moving)
            reference = reference[moving]
    x[batch.rows] = batch.x
    ran[batch.rows] = cfg.iterations
