"""Penetration depth (PD): how deep the hand reaches into the object."""
from __future__ import annotations

import numpy as np
import trimesh
from numpy.typing import ArrayLike

from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.metrics import validation
from t2g_core.metrics.object_cache import ObjectCache, cache_or_temporary


def penetration_depth_cm(hand_verts: ArrayLike, obj_mesh: PartMesh, *, cache: ObjectCache | None = None) -> np.ndarray:
    """Per-grasp penetration depth in cm, shape (G,).

    hand_verts: (G, V, 3) or (V, 3) m, in the object's frame; obj_mesh:
    watertight object (m). PD is the largest exact distance to the object
    surface over the hand vertices inside the object, 0 when none is inside.
    """
    verts = validation.hand_vertices(hand_verts)
    num_grasps, num_verts, _ = verts.shape
    depth = np.zeros(num_grasps)
    with cache_or_temporary(cache) as objects:
        points = verts.reshape(-1, 3)
        inside = np.flatnonzero(objects.inside(obj_mesh, points))
        if len(inside):
            _, dist, _ = trimesh.proximity.closest_point(objects.mesh(obj_mesh), points[inside])
            np.maximum.at(depth, inside // num_verts, dist)
    return depth * 100.0
