"""Per-object and per-hand precomputation the grasp energies read.

``ObjectScene``: on one lattice, the object's signed distance (penetration,
contact normals) and, per part, the distance to that part (contacts are
measured against the named part only) and to the other parts (the distance
to their dense surface samples), plus surface points for the
hand-inside-object test.
``HandKit``: the hand, its vertex subset for the inner loop, the contact
candidates of every contact group, palm spheres, the synergy limits and the
hand's local palm frame. Metres throughout; object frame.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
import trimesh
from scipy.ndimage import distance_transform_edt
from scipy.spatial import cKDTree

from t2g_core.data.grasps.contact_regions import contact_groups
from t2g_core.data.grasps.synergy import synergy_limits
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.geometry.sdf import SDFGrid
from t2g_core.hand.base import DIGIT_JOINTS
from t2g_core.hand.regions import palm_normal, palmar_vertex_mask
from t2g_core.hand.subset import VertexSubset

PENETRATION_VERTICES = 300  # skin vertices checked against the object SDF in the inner loop
GRID_PADDING_M = 0.04  # beyond it the grids extrapolate by the distance to their box
PALM_FRACTIONS = (0.3, 0.6, 0.9)  # palm spheres: along wrist -> each finger's MCP


class FieldGrid(torch.nn.Module):
    """Several fields on one lattice, queried together (one trilinear ``grid_sample`` call).

    values: (C, X, Y, Z) m; lo: (3,) position of grid point (0, 0, 0); spacing: m.
    Same conventions as ``t2g_core.geometry.sdf.SDFGrid``, which holds one
    field: outside the box a query returns the border value plus the distance
    to the box, so every field keeps growing away from the object.
    """

    def __init__(self, values: torch.Tensor, lo: torch.Tensor, spacing: float) -> None:
        super().__init__()
        self.register_buffer("values", values.to(torch.float32).contiguous())
        self.register_buffer("lo", lo.to(torch.float32).reshape(3))
        self.spacing = float(spacing)
        self.register_buffer("hi", self.lo + self.spacing * (torch.tensor(values.shape[1:]) - 1))

    def query(self, points: torch.Tensor) -> torch.Tensor:
        """Values (..., C) at points (..., 3) m; differentiable in the points."""
        flat = points.reshape(-1, 3)
        inner = torch.minimum(torch.maximum(flat, self.lo), self.hi)
        outside = torch.linalg.vector_norm(flat - inner, dim=-1)
        norm = (2.0 * (inner - self.lo) / (self.hi - self.lo) - 1.0).flip(-1)  # grid_sample order: z, y, x
        sampled = torch.nn.functional.grid_sample(
            self.values[None], norm.view(1, -1, 1, 1, 3), mode="bilinear", padding_mode="border", align_corners=True
        ).view(self.values.shape[0], -1)
        return (sampled + outside).T.reshape(*points.shape[:-1], -1)


SDF, PART, REST = 0, 1, 2  # the channels of a part's fields


@dataclass
class ObjectScene:
    """The object for the energies, object frame, metres.

    part_fields: per part p, a FieldGrid with channels ``SDF`` (signed
    distance to the object, negative inside), ``PART`` (distance to part p)
    and ``REST`` (distance to the other parts; large for a one-part object),
    so a hand aimed at p samples only its three channels; sdf: the object's
    SDFGrid (same lattice); points: (N, 3) surface points for the
    hand-inside-object test.
    """

    part_fields: tuple[FieldGrid, ...]
    sdf: SDFGrid
    points: torch.Tensor

    @property
    def num_parts(self) -> int:
        return len(self.part_fields)

    def query(self, points: torch.Tensor, part: torch.Tensor) -> torch.Tensor:
        """(B, S, 3) channels SDF, PART, REST at points (B, S, 3) m for hands aimed at part (B,)."""
        out = points.new_zeros(*points.shape[:-1], 3)
        for p in torch.unique(part).tolist():
            rows = torch.nonzero(part == p).flatten()
            out = out.index_put((rows,), self.part_fields[p].query(points[rows]))
        return out


NO_OTHER_PART_M = 1.0  # "distance to the other parts" of a one-part object
EXACT_BAND_M = 0.03  # part distances are exact this close to the part; farther they only guide


def part_distance(points: np.ndarray, lattice: np.ndarray, shape: tuple[int, int, int], lo: np.ndarray,
                  spacing: float) -> np.ndarray:
    """Distance (m) from each lattice point (shape) to the nearest of ``points`` (N, 3).

    Exact within ``EXACT_BAND_M`` (a bounded nearest-neighbour query, which
    prunes far queries early); beyond it, the Euclidean distance transform
    to the lattice cells holding the points, which is within a cell of the
    truth and never below the band, so the field stays continuous enough to
    pull a far hand towards the part.
    """
    exact, _ = cKDTree(points).query(lattice, distance_upper_bound=EXACT_BAND_M)
    cells = np.clip(np.rint((points - lo) / spacing).astype(np.int64), 0, np.array(shape) - 1)
    empty = np.ones(shape, dtype=bool)
    empty[tuple(cells.T)] = False
    far = np.maximum(distance_transform_edt(empty) * spacing, EXACT_BAND_M).reshape(-1)
    return np.where(np.isfinite(exact), exact, far).reshape(shape)


def object_scene(mesh: PartMesh, points: np.ndarray, labels: np.ndarray, num_parts: int,
                 inside_points: np.ndarray, resolution: int = 64) -> ObjectScene:
    """Build the scene of one object: mesh (m), dense labelled surface samples points (N, 3) /
    labels (N,), and the points (M, 3) used for the hand-inside-object test."""
    sdf = SDFGrid.from_mesh(mesh.to_trimesh(), resolution=resolution, padding=GRID_PADDING_M)
    shape = tuple(sdf.values.shape)
    lattice = (sdf.lo.numpy() + sdf.spacing * np.stack(np.indices(shape), axis=-1)).reshape(-1, 3)

    def distance(mask: np.ndarray) -> np.ndarray:
        if not mask.any():
            return np.full(shape, NO_OTHER_PART_M)
        return part_distance(points[mask], lattice, shape, sdf.lo.numpy(), sdf.spacing)

    fields = tuple(
        FieldGrid(torch.as_tensor(np.stack([sdf.values.numpy(), distance(labels == p), distance(labels != p)])),
                  sdf.lo, sdf.spacing)
        for p in range(num_parts)
    )
    return ObjectScene(fields, sdf, torch.as_tensor(inside_points, dtype=torch.float32))


@dataclass
class HandKit:
    """Everything per hand model.

    subset: the inner-loop hand; groups: contact group names; cand_rows
    (G * M,) subset rows of the candidates, group after group, each group
    padded to M rows by repeating its own rows (so a reshape to (G, M) gives
    per-group minima); cand_group (G * M,) their group index;
    palm_pairs (12, 2) joint pairs and palm_fraction (12,), palm_radius (12,)
    m of the palm spheres; q_lower/q_upper (17,) rad; local_palm/local_fingers
    (3,) palm normal and wrist-to-middle-MCP direction at rest; palmar (V,) bool the palmar-side
    vertices (``palmar_vertex_mask``); dorsal_rows: subset rows of the other ones (back of the
    hand, nails, knuckles).
    """

    hand: torch.nn.Module
    subset: VertexSubset
    groups: tuple[str, ...]
    cand_rows: torch.Tensor
    cand_group: torch.Tensor
    palm_pairs: torch.Tensor
    palm_fraction: torch.Tensor
    palm_radius: torch.Tensor
    q_lower: torch.Tensor
    q_upper: torch.Tensor
    local_palm: np.ndarray
    local_fingers: np.ndarray
    palmar: np.ndarray
    dorsal_rows: torch.Tensor

    def group_index(self, name: str) -> int:
        return self.groups.index(name)

    def palm_spheres(self, joints: torch.Tensor) -> torch.Tensor:
        """(B, 12, 3) palm sphere centres from posed joints (B, 21, 3)."""
        a = joints[:, self.palm_pairs[:, 0]]
        b = joints[:, self.palm_pairs[:, 1]]
        return a + self.palm_fraction[:, None] * (b - a)


def hand_kit(hand: torch.nn.Module) -> HandKit:
    """Precompute the kit of ``hand`` (a ``t2g_core.hand.HandModel``); deterministic."""
    groups = contact_groups(hand)
    names = tuple(sorted(groups))
    with torch.no_grad():
        rest = hand(torch.zeros(1, 48))
    rest_v = rest.vertices[0].numpy().astype(np.float64)
    rest_j = rest.joints[0].numpy().astype(np.float64)
    spread = np.linspace(0, hand.num_vertices - 1, PENETRATION_VERTICES).astype(np.int64)
    tips = np.concatenate([v.cpu().numpy() for v in hand.tip_vertex_ids.values()])
    ids = np.unique(np.concatenate([groups[n] for n in names] + [spread, tips, hand.tip_anchor_ids.cpu().numpy()]))
    subset = VertexSubset(hand, torch.as_tensor(ids))
    rows = [subset.rows(groups[n]) for n in names]
    width = max(len(r) for r in rows)
    cand_rows = torch.cat([r[torch.arange(width) % len(r)] for r in rows])
    cand_group = torch.arange(len(rows)).repeat_interleave(width)

    mcps = [DIGIT_JOINTS[f][0] for f in ("index", "middle", "ring", "little")]
    pairs = np.array([(0, m) for m in mcps for _ in PALM_FRACTIONS])
    frac = np.tile(PALM_FRACTIONS, len(mcps))
    centres = rest_j[pairs[:, 0]] + frac[:, None] * (rest_j[pairs[:, 1]] - rest_j[pairs[:, 0]])
    skin = trimesh.Trimesh(rest_v, hand.faces_np, process=False)
    _, radius, _ = trimesh.proximity.closest_point(skin, centres)

    lower, upper = synergy_limits(hand.limit_lower, hand.limit_upper)
    fingers = rest_j[DIGIT_JOINTS["middle"][0]] - rest_j[0]
    palmar = palmar_vertex_mask(skin.vertex_normals, hand.layer.lbs_weights.detach().cpu().numpy(),
                                rest_j[:16], hand.frames.cpu().numpy(), tips)
    return HandKit(
        hand=hand, subset=subset, groups=names, cand_rows=cand_rows, cand_group=cand_group,
        palm_pairs=torch.as_tensor(pairs), palm_fraction=torch.as_tensor(frac, dtype=torch.float32),
        palm_radius=torch.as_tensor(radius, dtype=torch.float32), q_lower=lower, q_upper=upper,
        local_palm=palm_normal(rest_j[:16]), local_fingers=fingers / np.linalg.norm(fingers), palmar=palmar,
        dorsal_rows=torch.as_tensor(np.flatnonzero(~palmar[ids])),
    )
