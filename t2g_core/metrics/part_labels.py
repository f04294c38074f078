"""Which object part a grasp holds (the contact labeller), and part accuracy.

The same rule labels the training grasps and scores the generated ones:
every object point inside the hand or within a few mm of the hand surface is
a contact point; the part with the most contact points names the grasp.
"""
from __future__ import annotations

import numpy as np
import trimesh
from numpy.typing import ArrayLike
from tqdm import tqdm

from t2g_core.errors import InputError
from t2g_core.geometry.inside import contains
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.metrics import validation
from t2g_core.metrics.proximity import SurfaceProximity, in_bounds

LABEL_THRESHOLD_M = 0.005
NUM_LABEL_SAMPLES = 4096  # object points drawn when none are given
NO_CONTACT = -1


def _labelled_points(obj_mesh: PartMesh, obj_points, obj_point_labels) -> tuple[np.ndarray, np.ndarray, int]:
    """Object points (P, 3) m, their part index (P,), and the number of parts."""
    if (obj_points is None) != (obj_point_labels is None):
        raise InputError("give obj_points and obj_point_labels together, or neither (to sample the mesh)")
    if not isinstance(obj_mesh, PartMesh):
        raise InputError(f"obj_mesh must be a t2g_core PartMesh, got {type(obj_mesh).__name__}")
    num_parts = len(obj_mesh.part_names)
    if obj_points is None:
        mesh = validation.object_trimesh(obj_mesh)
        if obj_mesh.face_labels is None or np.shape(obj_mesh.face_labels) != (len(mesh.faces),):
            raise InputError("obj_mesh needs one face label per face here; or pass labelled obj_points")
        points, face = trimesh.sample.sample_surface(mesh, NUM_LABEL_SAMPLES, seed=0)
        labels = np.asarray(obj_mesh.face_labels, dtype=np.int64)[face]
    else:
        points = np.asarray(obj_points, dtype=np.float64)
        labels = np.asarray(obj_point_labels).astype(np.int64)
        if points.ndim != 2 or points.shape[1] != 3 or not np.isfinite(points).all():
            raise InputError(f"obj_points must be a finite (P, 3) array in metres, got shape {points.shape}")
        if labels.shape != (len(points),):
            raise InputError(f"obj_point_labels must have shape ({len(points)},), got {labels.shape}")
    num_parts = num_parts or int(labels.max(initial=-1)) + 1
    if len(labels) and (labels.min() < 0 or labels.max() >= num_parts):
        raise InputError(f"part labels must lie in 0..{num_parts - 1} (the object's part names)")
    return points, labels, num_parts


def contact_part_labels(
    hand_verts: ArrayLike,
    hand_faces: ArrayLike,
    obj_mesh: PartMesh,
    obj_points=None,
    obj_point_labels=None,
    threshold_m: float = LABEL_THRESHOLD_M,
    *,
    progress: bool = False,
) -> np.ndarray:
    """(G,) int64: index into ``obj_mesh.part_names`` of the part each grasp holds, -1 with no contact.

    hand_verts: (G, V, 3) or (V, 3) m in the object's frame; hand_faces:
    (F, 3) of a closed hand surface. obj_points (P, 3) m with part indices
    obj_point_labels (P,); when both are None, 4,096 points are sampled
    from the mesh (seed 0) and labelled by ``obj_mesh.face_labels``. A point
    is in contact when inside the hand or within ``threshold_m`` (default
    5 mm, exact distance) of its surface. Ties go to the lower part index.
    """
    verts = validation.hand_vertices(hand_verts)
    faces = validation.hand_faces(hand_faces, verts.shape[1], closed=True)
    thr = validation.threshold(threshold_m, "threshold_m")
    points, labels, num_parts = _labelled_points(obj_mesh, obj_points, obj_point_labels)
    out = np.full(len(verts), NO_CONTACT, dtype=np.int64)
    for g, hand in enumerate(tqdm(verts, desc="contact labels", unit="grasp", disable=not progress)):
        near = np.flatnonzero(in_bounds(points, hand.min(axis=0), hand.max(axis=0), thr))
        if len(near) == 0:
            continue
        contact = contains(trimesh.Trimesh(hand, faces, process=False), points[near])
        rest = np.flatnonzero(~contact)
        if len(rest):
            contact[rest] = SurfaceProximity(hand, faces).within(points[near[rest]], thr)
        votes = np.bincount(labels[near[contact]], minlength=num_parts)
        if votes.any():
            out[g] = int(np.argmax(votes))
    return out


def part_accuracy(pred_labels: ArrayLike, target_labels: ArrayLike) -> float:
    """Percent of grasps whose predicted part index equals the target part index.

    pred_labels, target_labels: (G,) int; a prediction of -1 (no contact) is wrong.
    """
    pred = np.asarray(pred_labels).reshape(-1)
    target = np.asarray(target_labels).reshape(-1)
    if pred.shape != target.shape or len(pred) == 0:
        raise InputError(
            "pred_labels and target_labels must be non-empty and equally long, "
            f"got {pred.shape} and {target.shape}"
        )
    return float(100.0 * np.mean(pred == target))
