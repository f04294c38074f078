"""Per-grasp scores from the object cloud, and the ranking key.

Contact: object points within ``CONTACT_M`` of a hand vertex. Each contact
point carries the part label the segmenter gave it, and the grasp's
``contact_part`` is the part with the most contact points (the rule that
labels the training grasps); its ``part_confidence`` is the segmenter's mean
probability of the named part over its contact points, so a client can tell a
grasp on a surely found part from one on a doubtful one. Its ``palmar_share``
is the share of the hand's touching skin (within ``PALMAR_TOUCH_M`` of the
object field's surface) on the palmar side, as people grasp (the ground truth's
filter asks 90 % of it). The ranking key is documented in ``rank_key``.
"""
from __future__ import annotations

import numpy as np
import torch
from scipy.spatial import cKDTree

from t2g_core.data.grasps.filters import palmar_share
from t2g_core.data.grasps.scene import hand_kit
from t2g_core.hand.base import FINGERS
from t2g_core.optim.object_field import SDF, ObjectField

CONTACT_M = 0.005
NO_CONTACT = "none"
# m: skin this close to the object field's surface (which stands the field's point radius clear of the
# cloud) touches, for the palmar share; chosen on val.
PALMAR_TOUCH_M = 0.001


def score_grasps(
    vertices: torch.Tensor,
    tip_ids: dict[str, torch.Tensor],
    fingers: np.ndarray,
    points: np.ndarray,
    point_labels: np.ndarray,
    part_names: tuple[str, ...],
    target_part: str,
    field: ObjectField,
    part_probability: np.ndarray | None = None,
    hold_cm: np.ndarray | None = None,
    palmar_mask: np.ndarray | None = None,
) -> dict[str, np.ndarray]:
    """Scores of G grasps; vertices (G, V, 3) m, points (N, 3) m with labels (N,) into part_names.

    Returns arrays (G,): penetration_cm (deepest hand vertex inside the object
    field), tip_distance_cm (mean over used fingers of the closest tip vertex
    to the surface), contact_points, on_part_share (share of contact points on
    the named part), contact_part (str: the part touched most, or "none"), score;
    with ``part_probability`` (N,), the segmenter's probability that each point
    lies on the named part, also part_confidence (its mean over the contact
    points; 0 without contact); with ``hold_cm`` (G,), how far each grasp let the object move in
    the hold check (``pipeline.hold_check``), also hold_cm, and the score counts it; with
    ``palmar_mask`` (V,) bool, the hand's palmar-side vertices (``palmar_mask``), also palmar_share
    (0..1, NaN without touching skin), and the score counts it.
    """
    with torch.no_grad():
        sdf = field.query(vertices, channels=(SDF,))[..., 0].cpu().numpy()
    pen_cm = np.clip(-sdf.min(axis=1), 0.0, None) * 100.0
    tips = np.stack([np.abs(sdf[:, tip_ids[f].cpu().numpy()]).min(axis=1) for f in FINGERS], axis=1)
    use = np.asarray(fingers, dtype=np.float64)
    tip_cm = (tips * use).sum(1) / np.maximum(use.sum(1), 1.0) * 100.0

    grasp_of, point_of = contact_pairs(vertices.detach().cpu().numpy(), points)
    counts = _count(grasp_of, point_labels[point_of], len(sdf), len(part_names))
    total = counts.sum(1)
    target = part_names.index(target_part)
    share = np.where(total > 0, counts[:, target] / np.maximum(total, 1), 0.0)
    contact_part = np.array([part_names[i] if t > 0 else NO_CONTACT for i, t in zip(counts.argmax(1), total)],
                            dtype=object)
    palmar = None if palmar_mask is None else palmar_share(sdf < PALMAR_TOUCH_M, palmar_mask)
    out = {
        "penetration_cm": pen_cm,
        "tip_distance_cm": tip_cm,
        "contact_points": total,
        "on_part_share": share,
        "contact_part": contact_part,
        "score": rank_key(share, pen_cm, tip_cm, hold_cm, palmar),
    }
    if palmar is not None:
        out["palmar_share"] = palmar
    if hold_cm is not None:
        out["hold_cm"] = np.asarray(hold_cm, dtype=np.float64)
    if part_probability is not None:
        summed = np.bincount(grasp_of, weights=np.asarray(part_probability, np.float64)[point_of],
                             minlength=len(total))
        out["part_confidence"] = np.where(total > 0, summed / np.maximum(total, 1), 0.0)
    return out


def contact_pairs(vertices: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(grasp, point) index pairs, each once: the cloud points (N, 3) m within ``CONTACT_M`` of any
    vertex of each grasp (vertices (G, V, 3) m), as two (K,) int arrays sorted by grasp."""
    v_count = vertices.shape[1]
    flat = vertices.reshape(-1, 3)
    cloud = cKDTree(points)
    # Only the vertices with a cloud point this close can touch one (a few percent of a hand's):
    # one nearest-point query sorts them out, and the pair search runs on them alone. The query's
    # bound excludes its boundary, the pair search includes it: the bound is a hair wider.
    dist, _ = cloud.query(flat, distance_upper_bound=CONTACT_M * (1.0 + 1e-6))
    near = np.flatnonzero(np.isfinite(dist))
    if not len(near):
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty
    pairs = cKDTree(flat[near]).sparse_distance_matrix(cloud, CONTACT_M, output_type="ndarray")
    touched = np.unique((near[pairs["i"]] // v_count) * len(points) + pairs["j"])
    return touched // len(points), touched % len(points)


def _count(grasp_of: np.ndarray, label_of: np.ndarray, g_count: int, num_parts: int) -> np.ndarray:
    """(G, num_parts) int: contact pairs counted per grasp and label."""
    counts = np.zeros((g_count, num_parts), dtype=np.int64)
    np.add.at(counts, (grasp_of, label_of), 1)
    return counts


def rank_key(on_part_share: np.ndarray, penetration_cm: np.ndarray, tip_distance_cm: np.ndarray,
             hold_cm: np.ndarray | None = None, palmar_share: np.ndarray | None = None) -> np.ndarray:
    """Higher is better: share of contact on the named part (0..1), minus 0.5 per cm of
    penetration, minus 0.1 per cm of mean distance of the used fingertips to the surface; with
    ``hold_cm``, minus 0.2 per cm the object moved in the hold check; with ``palmar_share``,
    minus 0.5 times the share of touching skin off the palmar side (all of it without touching
    skin). The weights were chosen on val: a grasp wholly on the part but touching with the
    back of the hand still beats one with under half its contact on the part."""
    key = on_part_share - 0.5 * penetration_cm - 0.1 * tip_distance_cm
    if hold_cm is not None:
        key = key - 0.2 * np.asarray(hold_cm, dtype=np.float64)
    if palmar_share is not None:
        key = key - 0.5 * (1.0 - np.nan_to_num(np.asarray(palmar_share, dtype=np.float64), nan=0.0))
    return key


def palmar_mask(hand) -> np.ndarray:
    """(V,) bool: the palmar-side vertices of ``hand`` (a ``t2g_core.hand.HandModel``): the palm and
    the finger pads and sides, as the ground truth's filter takes them (``HandKit.palmar``)."""
    return hand_kit(hand).palmar
