"""Initial hands for the optimiser: type pre-shape, shape, approach and a stand-off found by sweeping in.

Each hand starts from its type's pre-shape opened up (bends scaled by the
type's ``start_curl``), with its grasp centre (the mean of its contact candidates)
on the approach line through the target point. Like GraspIt's approach
step, the hand is swept in along that line (``SWEEP_STEPS`` stand-offs,
all evaluated at once) and stops at the last stand-off before its skin first
reaches ``TOUCH_M`` into the object, then backs off by ``BACK_OFF_M``.
Shapes (betas) are drawn per grasp, normal with std ``BETA_STD`` clipped to
+-``BETA_CLIP`` (the open hand stays plausible within +-3).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
import trimesh

from t2g_core.data.grasps.approach import frame_rotations, palm_frames, sample_approaches
from t2g_core.data.grasps.energy import BatchSpec
from t2g_core.data.grasps.optimise import HandState, place, pose_local
from t2g_core.data.grasps.part_shape import PartShape
from t2g_core.data.grasps.scene import HandKit, ObjectScene
from t2g_core.data.grasps.synergy import PARAMS, synergy_vector
from t2g_core.data.grasps.types import GraspType
from t2g_core.hand.subset import SubsetOutput

SWEEP = (0.12, -0.04)  # stand-offs (m) of the grasp centre from the target, far to near
SWEEP_STEPS = 17
TOUCH_M = 0.001
BACK_OFF_M = 0.003
BETA_STD, BETA_CLIP = 0.6, 1.5
WRAPPING = ("power_small", "power_large", "hook")  # fingers cross the part's long axis
PALM_PULL = 4.0  # contact weight of the palm in power grasps
PRIOR_BASE, PRIOR_IDLE = 0.2, 2.0  # prior weights: fingers in the grasp / fingers not in it
# Parameters that close the hand (bends, and the thumb's swing across the palm): scaled by start_curl.
_CLOSING = np.array([p.endswith(("_mcp", "_pip", "_ip")) or p in ("thumb_spread", "thumb_cmc") for p in PARAMS])


@dataclass
class PartSamples:
    """Dense surface samples of one part: points (N, 3) m, outward normals (N, 3), and its shape."""

    points: np.ndarray
    normals: np.ndarray
    shape: PartShape


def batch_spec(kit: HandKit, parts: np.ndarray, types: list[GraspType]) -> BatchSpec:
    """The BatchSpec of hands aimed at ``parts`` (B,) with grasp ``types`` (B,)."""
    active = torch.zeros(len(types), len(kit.groups))
    prior = torch.full((len(types), len(PARAMS)), PRIOR_BASE)
    for b, t in enumerate(types):
        active[b, [kit.group_index(g) for g in t.contacts]] = 1.0
        if t.palm:
            active[b, kit.group_index("palm")] = PALM_PULL
        idle = [i for i, p in enumerate(PARAMS) if p.split("_")[0] not in t.fingers]
        prior[b, idle] = PRIOR_IDLE
    return BatchSpec(
        part=torch.as_tensor(parts, dtype=torch.long),
        active=active,
        closure=torch.tensor([float(t.opposition) for t in types]),
        q_pre=torch.stack([synergy_vector(t.preshape) for t in types]),
        prior_weight=prior,
        press=torch.tensor([t.press for t in types]),
    )


def initial_states(kit: HandKit, scene: ObjectScene, mesh: trimesh.Trimesh, samples: list[PartSamples],
                   spec: BatchSpec, types: list[GraspType], rng: np.random.Generator) -> HandState:
    """Initial HandState of the hands described by ``spec`` / ``types`` (object frame, m)."""
    b = len(types)
    parts = spec.part.numpy()
    betas = torch.as_tensor(np.clip(rng.normal(0.0, BETA_STD, (b, 10)), -BETA_CLIP, BETA_CLIP), dtype=torch.float32)
    q_open = spec.q_pre.clone()
    curl = torch.tensor([t.start_curl for t in types])[:, None]
    q_open[:, torch.as_tensor(_CLOSING)] *= curl
    with torch.no_grad():
        local = pose_local(kit, q_open, betas)
    cand = local.vertices[:, kit.cand_rows]  # (B, C, 3)
    weight = spec.active[:, kit.cand_group]  # (B, C)
    centre = (weight[..., None] * cand).sum(1) / weight.sum(1, keepdim=True)

    targets = np.zeros((b, 3))
    dirs = np.zeros((b, 3))
    across = np.zeros((b, 3))
    for p in np.unique(parts):
        rows = np.flatnonzero(parts == p)
        s = samples[p]
        wraps = np.array([types[r].name in WRAPPING for r in rows])
        for sel, side in ((rows[wraps], s.shape.axis), (rows[~wraps], None)):
            if len(sel):
                targets[sel], dirs[sel] = sample_approaches(mesh, s.points, s.normals, len(sel), rng, side_of=side)
        across[rows[wraps]] = s.shape.axis
    palm, fingers = palm_frames(dirs, rng, across)
    rot = torch.as_tensor(frame_rotations(kit.local_palm, kit.local_fingers, palm, fingers), dtype=torch.float32)

    stand = torch.linspace(*SWEEP, SWEEP_STEPS)  # (K,)
    tgt = torch.as_tensor(targets, dtype=torch.float32)
    d = torch.as_tensor(dirs, dtype=torch.float32)
    with torch.no_grad():
        pos = tgt[:, None] + stand[None, :, None] * d[:, None]  # (B, K, 3)
        k = len(stand)
        moved = place(
            _repeat(local, k), rot.repeat_interleave(k, 0), centre.repeat_interleave(k, 0), pos.reshape(-1, 3)
        )
        depth = torch.relu(-scene.sdf.query(moved.vertices)).amax(dim=1).reshape(b, k)
    clear = torch.cumprod((depth <= TOUCH_M).to(torch.int64), dim=1)  # 1 until the first touch
    last = (clear.sum(1) - 1).clamp(min=0)
    best = stand[last] + BACK_OFF_M
    position = tgt + best[:, None] * d
    return HandState(rot, centre, position, q_open, betas)


def _repeat(out: SubsetOutput, k: int) -> SubsetOutput:
    """Each hand of a SubsetOutput repeated k times (hand-major)."""
    return SubsetOutput(*(t.repeat_interleave(k, 0) for t in (out.vertices, out.normals, out.joints)))
