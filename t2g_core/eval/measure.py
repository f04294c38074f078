"""Per-grasp metrics of generated (or ground-truth) grasps on one object, pooled into ``t2g eval`` rows."""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from t2g_core import metrics
from t2g_core.data.grasps.filters import TOUCH_M, palmar_share
from t2g_core.eval.in_child import call_in_child
from t2g_core.eval.objects import EvalObject
from t2g_core.gripper import gripper_grasps
from t2g_core.optim import build_object_field


@dataclass
class PerGrasp:
    """Metric arrays of G grasps (canonical object frame).

    pd_cm, siv_cm3, sd_cm (G,) float; pred_parts / target_parts (G,) int part
    indices (-1: no contact); in_contact (G,) bool; joints (G, 21, 3) m;
    palmar_share (G,): the share of each hand's contact skin on the palmar side (NaN without contact);
    gripper_valid (G,) bool: a valid gripper grasp closing on the named part (by the dataset's
    labels); gripper_held (G,) bool: that gripper grasp held the object in the gripper simulation;
    object_ids (G,) str: the object of each grasp; part_keys (G,) str: "category/part" it was asked for.
    A metric the run skips (``SKIPPABLE``) is None.
    """

    pd_cm: np.ndarray
    siv_cm3: np.ndarray
    sd_cm: np.ndarray | None
    pred_parts: np.ndarray
    target_parts: np.ndarray
    in_contact: np.ndarray
    palmar_share: np.ndarray
    joints: np.ndarray
    gripper_valid: np.ndarray | None
    gripper_held: np.ndarray | None
    object_ids: np.ndarray
    part_keys: np.ndarray

    def __len__(self) -> int:
        return len(self.pd_cm)

    @classmethod
    def concat(cls, items: list["PerGrasp"]) -> "PerGrasp":
        def join(name):
            parts = [getattr(i, name) for i in items]
            return None if any(p is None for p in parts) else np.concatenate(parts)

        return cls(**{f.name: join(f.name) for f in fields(cls)})


# Metrics a run may leave out (``t2g eval --skip``): the two simulations cost most of a row's time.
SKIPPABLE = ("sd", "gripper")


def measure(vertices: np.ndarray, faces: np.ndarray, joints: np.ndarray, target_parts: np.ndarray,
            obj: EvalObject, cache: metrics.ObjectCache, palmar_mask: np.ndarray,
            skip: frozenset[str] = frozenset()) -> PerGrasp:
    """Every metric of G grasps on ``obj``: vertices (G, V, 3) m and joints (G, 21, 3) m in the
    object's canonical frame, faces (F, 3) of the closed hand surface, target_parts (G,) the part
    index each prompt named. Part labels come from the contact labeller on the dataset's labelled
    surface points (the rule that labelled the training grasps). Gripper grasps come from the
    hands on those labelled points (``t2g_core.gripper``) and are held or not by
    ``metrics.gripper_hold`` at the object's mass, gravity along -z. palmar_mask (V,) bool: the
    hand's palmar-side vertices (``pipeline.scoring.palmar_mask``); skin touches within the
    ground-truth filter's touch distance. skip: metrics of ``SKIPPABLE`` left out (None)."""
    targets = np.asarray(target_parts, dtype=np.int64)
    valid, held = (None, None) if "gripper" in skip else gripper_checks(vertices, joints, targets, obj, cache)
    return PerGrasp(
        pd_cm=metrics.penetration_depth_cm(vertices, obj.mesh, cache=cache),
        siv_cm3=metrics.solid_intersection_volume_cm3(vertices, faces, obj.mesh, cache=cache),
        sd_cm=None if "sd" in skip else simulation_displacement(vertices, faces, obj, cache),
        pred_parts=metrics.contact_part_labels(vertices, faces, obj.mesh, obj.points, obj.labels),
        target_parts=targets,
        in_contact=metrics.grasp_in_contact(vertices, obj.mesh, cache=cache),
        palmar_share=palmar_share(metrics.vertices_in_contact(vertices, obj.mesh, TOUCH_M, cache=cache), palmar_mask),
        joints=np.asarray(joints, dtype=np.float64),
        gripper_valid=valid,
        gripper_held=held,
        object_ids=np.full(len(targets), obj.obj_id, dtype=object),
        part_keys=np.array([f"{obj.category}/{obj.part_names[int(t)]}" for t in targets], dtype=object),
    )


def simulation_displacement(vertices: np.ndarray, faces: np.ndarray, obj: EvalObject,
                            cache: metrics.ObjectCache) -> np.ndarray:
    """(G,) cm: the SD metric (``metrics.simulation_displacement_cm``) of G hands (vertices (G, V, 3) m,
    canonical frame) on ``obj``, computed in a forked child (``eval.in_child``): the same numbers,
    without PyBullet's memory for each simulated hand staying in this process. The object's convex
    decomposition is made here first, so ``cache`` keeps it for the next call."""
    try:
        cache.convex_parts(obj.mesh)
    except RuntimeError:  # VHACD failed: the metric warns here and counts every grasp as fallen
        return metrics.simulation_displacement_cm(vertices, faces, obj.mesh, cache=cache)
    return call_in_child(metrics.simulation_displacement_cm, vertices, faces, obj.mesh, cache=cache)


def gripper_checks(vertices: np.ndarray, joints: np.ndarray, target_parts: np.ndarray, obj: EvalObject,
                   cache: metrics.ObjectCache) -> tuple[np.ndarray, np.ndarray]:
    """(valid (G,), held (G,)) bool of the gripper grasps made from G hand grasps (canonical frame, m)
    on ``obj``'s labelled points, each aimed at its target part index; only valid ones are simulated."""
    targets = np.asarray(target_parts, dtype=np.int64)
    valid = np.zeros(len(targets), dtype=bool)
    poses, widths = np.full((len(targets), 4, 4), np.nan), np.full(len(targets), np.nan)
    field = build_object_field(obj.points)
    for part in np.unique(targets):  # one conversion per named part
        rows = np.flatnonzero(targets == part)
        grip = gripper_grasps(vertices[rows], joints[rows], obj.points, obj.labels, obj.part_names,
                              obj.part_names[int(part)], field)
        valid[rows], poses[rows], widths[rows] = grip.valid, grip.poses, grip.widths
    held = np.zeros(len(targets), dtype=bool)
    if valid.any():
        held[valid] = metrics.gripper_hold(poses[valid], widths[valid], obj.mesh, cache=cache)
    return valid, held


def null_row() -> dict[str, None | int]:
    """A row whose metrics do not apply (e.g. its model is absent): every value null, n_grasps 0."""
    return {key: (0 if key == "n_grasps" else None) for key in metrics.ROW_KEYS}


def row_of(per_grasp: PerGrasp | None, requested: int | None = None) -> dict[str, float | int | dict | None]:
    """The ``t2g eval`` row (``metrics.ROW_KEYS``) of pooled per-grasp metrics; a null row when there are none.
    requested: grasps the row asked for (its ``answered`` share); None for the ground truth."""
    if per_grasp is None or len(per_grasp) == 0:
        row = null_row()
        if requested:
            row["answered"] = 0.0
        return row
    return metrics.summarise(
        pd_cm=per_grasp.pd_cm, siv_cm3=per_grasp.siv_cm3, sd_cm=per_grasp.sd_cm, joints=per_grasp.joints,
        pred_parts=per_grasp.pred_parts, target_parts=per_grasp.target_parts, in_contact=per_grasp.in_contact,
        palmar_share=per_grasp.palmar_share,
        gripper_valid=per_grasp.gripper_valid, gripper_held=per_grasp.gripper_held,
        object_ids=per_grasp.object_ids, part_keys=per_grasp.part_keys, requested=requested,
    )
