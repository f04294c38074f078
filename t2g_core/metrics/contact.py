"""Hand-object contact: contact ratio and which fingers touch."""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike

from t2g_core.errors import InputError
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.hand.base import FINGERS
from t2g_core.metrics import validation
from t2g_core.metrics.object_cache import ObjectCache, cache_or_temporary
from t2g_core.metrics.proximity import in_bounds

CONTACT_THRESHOLD_M = 0.005  # a grasp touches the object (contact ratio)
FINGER_THRESHOLD_M = 0.004  # a fingertip touches the object


def _touching(points: np.ndarray, obj_mesh: PartMesh, threshold_m: float, objects: ObjectCache) -> np.ndarray:
    """(G, N) bool for (G, N, 3) points (m): inside the object or within ``threshold_m`` of its surface."""
    flat = points.reshape(-1, 3)
    touch = objects.inside(obj_mesh, flat)
    bounds = objects.mesh(obj_mesh).bounds
    near = np.flatnonzero(~touch & in_bounds(flat, bounds[0], bounds[1], threshold_m))
    if len(near):
        touch[near] = objects.proximity(obj_mesh).within(flat[near], threshold_m)
    return touch.reshape(points.shape[:2])


def vertices_in_contact(
    hand_verts: ArrayLike,
    obj_mesh: PartMesh,
    threshold_m: float = CONTACT_THRESHOLD_M,
    *,
    cache: ObjectCache | None = None,
) -> np.ndarray:
    """(G, V) bool: each hand vertex lies inside the object or within ``threshold_m`` (default 5 mm) of it.

    hand_verts: (G, V, 3) or (V, 3) m in the object's frame; distances are exact.
    """
    verts = validation.hand_vertices(hand_verts)
    thr = validation.threshold(threshold_m, "threshold_m")
    with cache_or_temporary(cache) as objects:
        return _touching(verts, obj_mesh, thr, objects)


def grasp_in_contact(
    hand_verts: ArrayLike,
    obj_mesh: PartMesh,
    threshold_m: float = CONTACT_THRESHOLD_M,
    *,
    cache: ObjectCache | None = None,
) -> np.ndarray:
    """(G,) bool: some hand vertex lies inside the object or within ``threshold_m`` (default 5 mm) of it.

    hand_verts: (G, V, 3) or (V, 3) m in the object's frame; distances are exact.
    """
    return vertices_in_contact(hand_verts, obj_mesh, threshold_m, cache=cache).any(axis=1)


def contact_ratio(
    hand_verts: ArrayLike,
    obj_mesh: PartMesh,
    threshold_m: float = CONTACT_THRESHOLD_M,
    *,
    cache: ObjectCache | None = None,
) -> float:
    """Percent of grasps in contact with the object (see ``grasp_in_contact``)."""
    return float(100.0 * grasp_in_contact(hand_verts, obj_mesh, threshold_m, cache=cache).mean())


def fingers_in_contact(
    hand_verts: ArrayLike,
    tip_ids: Mapping[str, np.ndarray],
    obj_mesh: PartMesh,
    threshold_m: float = FINGER_THRESHOLD_M,
    *,
    cache: ObjectCache | None = None,
) -> np.ndarray:
    """(G, 5) int 0/1 in the order thumb, index, middle, ring, little.

    A finger touches when any vertex of its tip set (``tip_ids[name]``:
    vertex indices) is inside the object or within ``threshold_m`` (default
    4 mm) of its surface. hand_verts: (G, V, 3) or (V, 3) m, object frame.
    """
    verts = validation.hand_vertices(hand_verts)
    thr = validation.threshold(threshold_m, "threshold_m")
    missing = [name for name in FINGERS if name not in tip_ids]
    if missing:
        raise InputError(f"tip_ids lacks fingers {missing}; give vertex ids for each of {list(FINGERS)}")
    ids = [np.asarray(tip_ids[name]).reshape(-1) for name in FINGERS]
    for name, idx in zip(FINGERS, ids):
        valid = len(idx) > 0 and np.issubdtype(idx.dtype, np.integer)
        if not valid or idx.min() < 0 or idx.max() >= verts.shape[1]:
            raise InputError(f"tip_ids[{name!r}] must be non-empty vertex indices in 0..{verts.shape[1] - 1}")
    all_ids = np.concatenate(ids)
    finger = np.repeat(np.arange(len(FINGERS)), [len(idx) for idx in ids])
    with cache_or_temporary(cache) as objects:
        touch = _touching(verts[:, all_ids], obj_mesh, thr, objects)  # (G, T)
    out = np.zeros((len(verts), len(FINGERS)), dtype=np.int64)
    for f in range(len(FINGERS)):
        out[:, f] = touch[:, finger == f].any(axis=1)
    return out
