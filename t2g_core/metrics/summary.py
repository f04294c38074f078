"""One evaluation row (the JSON of ``t2g eval``) from per-grasp metric arrays."""
from __future__ import annotations

import numpy as np

from t2g_core.errors import InputError
from t2g_core.metrics.diversity import diversity, entropy_over_seeds, per_group_diversity
from t2g_core.metrics.part_labels import part_accuracy

ROW_KEYS = (
    "pd_cm",
    "siv_cm3",
    "sd_cm_mean",
    "sd_cm_std",
    "sd_cm_by_part",
    "entropy",
    "entropy_seed_mean",
    "entropy_seed_std",
    "cluster_size_cm",
    "entropy_per_object",
    "cluster_size_per_object_cm",
    "part_acc",
    "part_acc_by_part",
    "answered",
    "contact_ratio",
    "palmar_contact",
    "gripper_valid",
    "gripper_success",
    "n_grasps",
)


PALMAR_MIN = 0.9  # share of contact skin on the palmar side from which a grasp counts as palmar


def _per_grasp(name: str, values) -> np.ndarray | None:
    if values is None:
        return None
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim == 0 or len(arr) == 0:
        raise InputError(f"{name} must hold one entry per grasp (a non-empty array), got shape {arr.shape}")
    return arr


def _labels(name: str, values) -> np.ndarray:
    arr = np.asarray(values)
    if arr.ndim != 1 or len(arr) == 0:
        raise InputError(f"{name} must hold one label per grasp (a non-empty 1-D array), got shape {arr.shape}")
    return arr


def summarise(
    *,
    pd_cm=None,
    siv_cm3=None,
    sd_cm=None,
    joints=None,
    pred_parts=None,
    target_parts=None,
    in_contact=None,
    palmar_share=None,
    gripper_valid=None,
    gripper_held=None,
    object_ids=None,
    part_keys=None,
    requested: int | None = None,
) -> dict[str, float | int | dict | None]:
    """One ``t2g eval`` row: a dict with the keys of ``ROW_KEYS``, in that order.

    Inputs are per-grasp arrays pooled over the test set, all of length G:
    pd_cm (G,) cm, siv_cm3 (G,) cm^3, sd_cm (G,) cm, joints (G, 21, 3) m
    (for ``diversity``; ``entropy_seed_mean`` / ``_std`` are the pooled entropy's mean and std
    over ``metrics.diversity.ENTROPY_SEEDS`` k-means seeds, ``entropy_over_seeds``),
    pred_parts / target_parts (G,) part indices (give both), in_contact (G,) bool
    (``grasp_in_contact``). PD, SIV, SD are means over grasps, SD std is the population std; part_acc and
    contact_ratio are percent. palmar_share (G,): each grasp's share of contact skin on the
    palmar side (0..1, NaN without contact; ``data.grasps.filters.palmar_share``);
    ``palmar_contact`` is the percent of grasps at or above ``PALMAR_MIN`` (the ground truth's
    filter: people touch with the palm and the finger pads). gripper_valid (G,) bool: the grasp gave a valid
    gripper grasp closing on the named part; gripper_held (G,) bool: that gripper
    grasp held the object in the gripper simulation; gripper_valid and
    gripper_success are their percent of all grasps (success: valid and held).
    object_ids (G,): the object of each grasp, for the per-object diversity (each object's
    grasps clustered alone, ``metrics.diversity.per_group_diversity``; the pooled figures
    mostly separate objects). part_keys (G,) str, e.g. "mug/handle": the named part of each
    grasp, for ``part_acc_by_part`` (percent per key, sorted) and ``sd_cm_by_part`` (mean SD in
    cm per key, sorted: where the grasps do not hold). requested: grasps asked for;
    ``answered`` is the percent of them that came back (failed requests make none).
    A metric whose input is None is None.
    """
    if (pred_parts is None) != (target_parts is None):
        raise InputError("give pred_parts and target_parts together, or neither")
    arrays = {
        "pd_cm": _per_grasp("pd_cm", pd_cm),
        "siv_cm3": _per_grasp("siv_cm3", siv_cm3),
        "sd_cm": _per_grasp("sd_cm", sd_cm),
        "joints": _per_grasp("joints", joints),
        "object_ids": None if object_ids is None else _labels("object_ids", object_ids),
        "part_keys": None if part_keys is None else _labels("part_keys", part_keys),
        "pred_parts": _per_grasp("pred_parts", pred_parts),
        "target_parts": _per_grasp("target_parts", target_parts),
        "in_contact": _per_grasp("in_contact", in_contact),
        "palmar_share": _per_grasp("palmar_share", palmar_share),
        "gripper_valid": _per_grasp("gripper_valid", gripper_valid),
        "gripper_held": _per_grasp("gripper_held", gripper_held),
    }
    lengths = {name: len(arr) for name, arr in arrays.items() if arr is not None}
    if len(set(lengths.values())) > 1:
        raise InputError(f"per-grasp inputs differ in length: {lengths}")

    def mean(arr):
        return None if arr is None else float(arr.mean())

    sd = arrays["sd_cm"]
    entropy, cluster_size = (None, None) if joints is None else diversity(joints)
    seed_mean, seed_std = (None, None) if joints is None else entropy_over_seeds(joints)
    obj_entropy, obj_size = (None, None)
    if joints is not None and object_ids is not None:
        obj_entropy, obj_size = per_group_diversity(arrays["joints"], arrays["object_ids"])
    by_part = sd_by_part = None
    if part_keys is not None:
        keys = arrays["part_keys"]
        names = sorted(set(keys.tolist()))
        if pred_parts is not None:
            by_part = {str(k): part_accuracy(arrays["pred_parts"][keys == k], arrays["target_parts"][keys == k])
                       for k in names}
        if sd is not None:
            sd_by_part = {str(k): float(sd[keys == k].mean()) for k in names}
    n = next(iter(lengths.values()), 0)
    return {
        "pd_cm": mean(arrays["pd_cm"]),
        "siv_cm3": mean(arrays["siv_cm3"]),
        "sd_cm_mean": mean(sd),
        "sd_cm_std": None if sd is None else float(sd.std()),
        "sd_cm_by_part": sd_by_part,
        "entropy": entropy,
        "entropy_seed_mean": seed_mean,
        "entropy_seed_std": seed_std,
        "cluster_size_cm": cluster_size,
        "entropy_per_object": obj_entropy,
        "cluster_size_per_object_cm": obj_size,
        "part_acc": None if pred_parts is None else part_accuracy(pred_parts, target_parts),
        "part_acc_by_part": by_part,
        "answered": None if not requested else float(100.0 * n / requested),
        "contact_ratio": None if in_contact is None else float(100.0 * (arrays["in_contact"] != 0).mean()),
        "palmar_contact": None if palmar_share is None
        else float(100.0 * (np.nan_to_num(arrays["palmar_share"], nan=0.0) >= PALMAR_MIN).mean()),
        "gripper_valid": None if gripper_valid is None else float(100.0 * (arrays["gripper_valid"] != 0).mean()),
        "gripper_success": None if gripper_valid is None or gripper_held is None
        else float(100.0 * ((arrays["gripper_valid"] != 0) & (arrays["gripper_held"] != 0)).mean()),
        "n_grasps": n,
    }
