"""Solid intersection volume (SIV): how much of the object's solid the hand occupies."""
from __future__ import annotations

import numpy as np
import trimesh
from numpy.typing import ArrayLike

from t2g_core.geometry.inside import contains
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.metrics import validation
from t2g_core.metrics.object_cache import ObjectCache, cache_or_temporary
from t2g_core.metrics.voxels import DEFAULT_PITCH_M


def solid_intersection_volume_cm3(
    hand_verts: ArrayLike,
    hand_faces: ArrayLike,
    obj_mesh: PartMesh,
    pitch_m: float = DEFAULT_PITCH_M,
    *,
    cache: ObjectCache | None = None,
) -> np.ndarray:
    """Per-grasp solid intersection volume in cm^3, shape (G,).

    hand_verts: (G, V, 3) or (V, 3) m in the object's frame; hand_faces:
    (F, 3) of a CLOSED hand surface; obj_mesh: watertight object (m).
    The object is voxelised at ``pitch_m`` (default 5 mm as in the older
    references; 1 mm is finer, with 125x the voxels, computed once per cache) and filled, keeping voxels whose centre is inside the
    object; SIV = (those centres inside the hand mesh) x pitch^3. It samples
    the true intersection volume, with a sampling error that shrinks with
    the pitch: compare values at one pitch only.
    """
    verts = validation.hand_vertices(hand_verts)
    faces = validation.hand_faces(hand_faces, verts.shape[1], closed=True)
    pitch = validation.threshold(pitch_m, "pitch_m")
    volume = np.zeros(len(verts))
    with cache_or_temporary(cache) as objects:
        voxels = objects.voxels(obj_mesh, pitch)
        for g, hand in enumerate(verts):
            centres = voxels.centres_in_box(hand.min(axis=0), hand.max(axis=0))
            volume[g] = np.count_nonzero(contains(trimesh.Trimesh(hand, faces, process=False), centres))
    return volume * pitch**3 * 1e6
