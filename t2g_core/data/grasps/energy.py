"""The grasp energy, batched over hands: each term is a (B,) tensor.

- contact: for each contact group the type needs, the distance (m) from the
  group's nearest candidate vertex to the named part's surface (negative,
  the SDF, once inside the object), minus a shrinking offset (coarse to
  fine: contacts first settle on an offset surface), in absolute value;
- align: 1 - cos between that vertex's skin normal and the direction into
  the object (minus the SDF gradient; GraspIt's contact energy), weighted
  towards close contacts;
- closure: linearised force closure (DexGraspNet): squared norm of the net
  wrench of unit normal forces at the group contacts (torque about their
  centroid in units of 5 cm), for types that hold by opposition; the normals
  are the SDF grid's gradient at the contacts, held fixed (not differentiated);
- penetration: summed depth (m) of skin vertices inside the object (SDF);
- others: summed closeness (m) of skin vertices to the object's other parts
  within ``LABEL_MARGIN_M`` (the contact labeller names the part with most
  contacts, so a grasp aimed at a handle should not rest on the body);
- dorsal: summed closeness (m) of the back of the hand, nails and knuckles
  (``HandKit.dorsal_rows``) to the object within ``DORSAL_MARGIN_M``: people
  touch with the palmar side, and the filters demand it;
- inside: object surface points inside the finger and palm spheres (summed
  overlap, m), which catches thin parts slipping between skin vertices;
- self: the hand's self-collision loss (m^2);
- prior: squared distance (rad^2) of the synergy vector to the type's
  pre-shape, weighted per parameter (fingers not in the grasp pull harder).
"""
from __future__ import annotations

from dataclasses import dataclass

import torch

from t2g_core.data.grasps.scene import PART, REST, SDF, HandKit, ObjectScene
from t2g_core.hand.subset import SubsetOutput

CLOSE_M = 0.01  # alignment counts fully within about this distance
LABEL_MARGIN_M = 0.008  # a little beyond the labeller's 5 mm contact distance
DORSAL_MARGIN_M = 0.004  # twice the filters' 2 mm touch distance
TORQUE_SCALE_M = 0.05


@dataclass(frozen=True)
class EnergyWeights:
    """Weights of the terms (their units in the module doc)."""

    contact: float = 100.0
    align: float = 5.0
    closure: float = 1.0
    penetration: float = 300.0
    others: float = 20.0
    dorsal: float = 30.0
    inside: float = 300.0
    self: float = 1.0e4
    prior: float = 0.5


@dataclass
class BatchSpec:
    """What each hand of a batch aims at.

    part: (B,) part index; active: (B, G) the contact weight of each group its
    type needs, 0 for the others (1, the palm of power grasps ``init.PALM_PULL``;
    it also weighs the contacts' centroid); closure: (B,) 1 where force closure applies; q_pre: (B, 17)
    pre-shapes; prior_weight: (B, 17) per-parameter prior weights; press:
    (B,) m, how far the contacts end up pressed into the surface.
    """

    part: torch.Tensor
    active: torch.Tensor
    closure: torch.Tensor
    q_pre: torch.Tensor
    prior_weight: torch.Tensor
    press: torch.Tensor

    def rows(self, idx: torch.Tensor) -> "BatchSpec":
        return BatchSpec(self.part[idx], self.active[idx], self.closure[idx], self.q_pre[idx],
                         self.prior_weight[idx], self.press[idx])


def group_contacts(kit: HandKit, world: SubsetOutput, fields: torch.Tensor
                   ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Per hand and contact group: the nearest candidate's distance (B, G) m to the hand's part
    (the SDF, negative, where the candidate is inside the object),
    its position and skin normal (B, G, 3). fields: (B, S, 3) the hands' part fields
    (``ObjectScene.query``) at the subset vertices."""
    b, g = len(world.vertices), len(kit.groups)
    cand = fields[:, kit.cand_rows]
    d = torch.where(cand[..., SDF] < 0, cand[..., SDF], cand[..., PART]).view(b, g, -1)  # (B, G, M), signed
    dist, arg = d.min(dim=2)
    rows = kit.cand_rows.view(g, -1)[torch.arange(g)[None], arg]  # (B, G) subset rows
    idx = rows[..., None].expand(-1, -1, 3)
    return dist, torch.gather(world.vertices, 1, idx), torch.gather(world.normals, 1, idx)


def grasp_energy(kit: HandKit, scene: ObjectScene, spec: BatchSpec, world: SubsetOutput, q: torch.Tensor,
                 near_points: torch.Tensor, offset: torch.Tensor, w: EnergyWeights) -> dict[str, torch.Tensor]:
    """All weighted terms (B,) and their sum under ``"total"``.

    world: the posed hand subset in the object frame; q: (B, 17) synergy
    vectors; near_points: (B, M, 3) object surface points near each hand;
    offset: (B,) target contact distance (m; negative presses into the surface).
    """
    fields = scene.query(world.vertices, spec.part)  # (B, S, 3)
    dist, pos, nrm = group_contacts(kit, world, fields)
    act = spec.active
    terms = {"contact": w.contact * (act * (dist - offset[:, None]).abs()).sum(1)}
    obj_normal = torch.nn.functional.normalize(scene.sdf.gradient(pos), dim=-1)  # outward, no grad
    closeness = torch.exp(-dist.detach() / CLOSE_M)
    terms["align"] = w.align * (act * closeness * (1.0 + (nrm * obj_normal).sum(-1))).sum(1)
    centre = (act[..., None] * pos).sum(1, keepdim=True) / act.sum(1).clamp(min=1.0)[:, None, None]
    torque = (act[..., None] * torch.cross(pos - centre, obj_normal, dim=-1)).sum(1) / TORQUE_SCALE_M
    terms["closure"] = w.closure * spec.closure * (torque * torque).sum(-1)

    terms["penetration"] = w.penetration * torch.relu(-fields[..., SDF]).sum(1)
    terms["others"] = w.others * torch.relu(LABEL_MARGIN_M - fields[..., REST]).sum(1)
    terms["dorsal"] = w.dorsal * torch.relu(DORSAL_MARGIN_M - fields[:, kit.dorsal_rows, SDF]).sum(1)

    hand_out = world.as_hand_output()
    proxies = kit.hand.collision_proxies(hand_out)
    centres = torch.cat([proxies.centres, kit.palm_spheres(world.joints)], dim=1)  # (B, K, 3)
    radii = torch.cat([proxies.radii, kit.palm_radius])
    gap = torch.cdist(centres, near_points)  # (B, K, M)
    terms["inside"] = w.inside * torch.relu(radii[None, :, None] - gap).sum((1, 2))
    terms["self"] = w.self * kit.subset.self_collision_loss(hand_out)
    terms["prior"] = w.prior * (spec.prior_weight * (q - spec.q_pre) ** 2).sum(1)
    terms["total"] = sum(terms.values())
    return terms
