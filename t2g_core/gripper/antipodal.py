"""Frames on the named part near a hand grasp, closing along the part's surface normal.

When no turn or tilt of the hand's own frame fits the gripper (a hand wrapped
round a mug's body spans more than a Franka Hand opens), the jaws can still
take the part where it is thin: the wall of a mug or a glass near its rim,
the rim of a pan, the narrow side of a flat body. These candidates anchor the
jaws at the named part's point nearest the hand's grasp centre and at points
spread over the part (nearest first), close along the cloud's normal there
(the smallest principal axis of its neighbours) and approach from directions
about that axis, towards the object's middle first (``anchored_frames``). Each anchor's opposite contact is where the closing line
leaves the object (the field's signed distance), so a solid part is taken
across its whole thickness. Metres, the cloud's frame.
"""
from __future__ import annotations

import numpy as np
import torch
from scipy.spatial import cKDTree

from t2g_core.geometry.sampling import farthest_point_indices
from t2g_core.gripper.frames import frames
from t2g_core.optim.object_field import SDF, ObjectField

ANCHORS = 24  # points spread over the part, besides the one nearest the hand's grasp
NORMAL_NEIGHBOURS = 24
APPROACH_STEP_DEG = 45.0  # approach directions about the closing axis
THICKNESS_STEP_M = 0.002  # along the closing line, where the object's inside ends


def part_anchors(part_points: np.ndarray, cloud_tree: cKDTree, centres: np.ndarray, nearest: np.ndarray,
                 count: int = ANCHORS) -> tuple[np.ndarray, np.ndarray]:
    """Anchors (M, A, 3) m and their unit normals (M, A, 3) per grasp centre (M, 3): the part's point
    nearest to it (nearest (M, 3)), then ``count`` points spread over the part (part_points (P, 3),
    farthest point sampling) nearest to the centre first; A = 1 + min(count, P). Normals from the
    whole cloud (``cloud_tree``, a cKDTree over it)."""
    part = np.asarray(part_points, dtype=np.float64)
    spread = part[farthest_point_indices(part, min(count, len(part)), np.random.default_rng(0))]
    order = np.argsort(np.linalg.norm(np.asarray(centres)[:, None] - spread[None], axis=-1), axis=1)
    anchors = np.concatenate([nearest[:, None], spread[order]], axis=1)
    normals = cloud_normals(anchors.reshape(-1, 3), cloud_tree).reshape(anchors.shape)
    return anchors, normals


def cloud_normals(at: np.ndarray, cloud_tree: cKDTree, neighbours: int = NORMAL_NEIGHBOURS) -> np.ndarray:
    """(K, 3) unit normals (sign arbitrary) at points ``at`` (K, 3) m of the cloud in ``cloud_tree``
    (a cKDTree): the direction of least spread of each point's nearest ``neighbours`` cloud points."""
    cloud = cloud_tree.data
    _, idx = cloud_tree.query(at, k=min(neighbours, len(cloud)))
    nb = cloud[np.asarray(idx).reshape(len(at), -1)]
    centred = nb - nb.mean(1, keepdims=True)
    _, vecs = np.linalg.eigh(np.einsum("kni,knj->kij", centred, centred))
    return vecs[:, :, 0]  # eigh sorts eigenvalues ascending


def exit_points(anchors: np.ndarray, normals: np.ndarray, field: ObjectField | None, reach: float
                ) -> np.ndarray:
    """(K, 3) where the line from each anchor (K, 3) along its normal (K, 3) leaves the object's inside
    (the field's SDF < 0), searched up to ``reach`` m in both directions; the anchor itself where no
    inside starts within a step (a thin wall, or no field)."""
    if field is None or not len(anchors):
        return anchors.copy()
    steps = np.arange(1, int(reach / THICKNESS_STEP_M) + 1) * THICKNESS_STEP_M          # (S,)
    out = anchors.copy()
    best = np.zeros(len(anchors))
    for sign in (1.0, -1.0):  # the normal's sign is arbitrary: the inside is on one side
        line = anchors[:, None] + sign * steps[None, :, None] * normals[:, None]        # (K, S, 3)
        with torch.no_grad():
            sdf = field.query(torch.as_tensor(line, dtype=field.grid.dtype, device=field.grid.device),
                              channels=(SDF,))[..., 0].cpu().numpy()
        inside = sdf < 0.0
        run = np.cumprod(inside, axis=1).sum(1)   # consecutive inside steps from the anchor
        depth = np.where(run > 0, steps[np.maximum(run - 1, 0)], 0.0)
        take = depth > best
        out[take] = anchors[take] + sign * depth[take, None] * normals[take]
        best = np.maximum(best, depth)
    return out


def anchored_frames(anchors: np.ndarray, exits: np.ndarray, normals: np.ndarray, approach: np.ndarray,
                    centroid: np.ndarray, step_deg: float = APPROACH_STEP_DEG) -> tuple[np.ndarray, np.ndarray]:
    """Frames (M, A * D, 4, 4) with x along each anchor's normal and origin at the anchor, and their
    contact pairs (M, A * D, 2, 3) (anchor, exit point), for anchors, exits and normals (M, A, 3),
    the hand's approach (M, 3) and the cloud's centroid (3,).

    z turns about x in ``step_deg`` steps (D = 360 / step_deg directions) from a reference: the
    direction from the anchor towards the centroid, made orthogonal to x, so the fingers slide
    over a plate's rim towards its middle (a pad's whole face on it, not one edge) and come
    down onto a mug's wall from above; where that direction runs along x, the hand's approach
    made orthogonal to x. Ordered by anchor rank plus turn (one anchor weighs as one step).
    """
    m, a = anchors.shape[:2]
    x = _unit(normals)
    inward = _unit(np.asarray(centroid, dtype=np.float64) - anchors)
    hand = np.broadcast_to(_unit(approach)[:, None], x.shape)
    # last resort (both along the normal): any direction across it
    z0 = np.cross(x, np.eye(3)[np.argmin(np.abs(x), axis=-1)])
    for ref, least in ((hand, 0.1), (inward, 0.3)):  # later ones take precedence where they are usable
        across = ref - (ref * x).sum(-1, keepdims=True) * x
        z0 = np.where((np.linalg.norm(across, axis=-1) >= least)[..., None], across, z0)
    z0 = _unit(z0)
    y0 = np.cross(z0, x)
    turns = np.arange(0.0, 360.0, step_deg)
    turns = np.where(turns > 180.0, turns - 360.0, turns)
    rank, turn = np.meshgrid(np.arange(a), turns, indexing="ij")
    order = np.argsort((rank + np.abs(turn) / step_deg).ravel(), kind="stable")
    rank, phi = rank.ravel()[order], np.deg2rad(turn.ravel()[order])
    c, s = np.cos(phi)[None, :, None], np.sin(phi)[None, :, None]
    xs, zs = x[:, rank], c * z0[:, rank] + s * y0[:, rank]                     # (M, A*D, 3)
    flat = frames(xs.reshape(-1, 3), np.cross(zs, xs).reshape(-1, 3), zs.reshape(-1, 3),
                  anchors[:, rank].reshape(-1, 3))
    pairs = np.stack([anchors[:, rank], exits[:, rank]], axis=2)
    return flat.reshape(m, len(order), 4, 4), pairs


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-12)
