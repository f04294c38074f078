"""Coerce and check the plain-array inputs of the metrics (hands, thresholds); objects are checked by
``geometry.validate``. Bad input raises InputError."""
from __future__ import annotations

import numpy as np
import trimesh
from numpy.typing import ArrayLike

from t2g_core.errors import InputError
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.geometry.validate import check_mesh


def hand_vertices(hand_verts: ArrayLike, name: str = "hand_verts") -> np.ndarray:
    """Hand vertices as a finite ``(G, V, 3)`` float64 array in metres; ``(V, 3)`` is one grasp."""
    verts = np.asarray(hand_verts, dtype=np.float64)
    if verts.ndim == 2:
        verts = verts[None]
    if verts.ndim != 3 or verts.shape[-1] != 3 or verts.shape[0] == 0 or verts.shape[1] == 0:
        raise InputError(f"{name} must have shape (G, V, 3) or (V, 3) in metres, got {np.shape(hand_verts)}")
    if not np.isfinite(verts).all():
        raise InputError(f"{name} contains NaN or infinite coordinates; drop or fix those grasps")
    return verts


def hand_faces(faces: ArrayLike, num_vertices: int, closed: bool = True) -> np.ndarray:
    """Hand faces as ``(F, 3)`` int64 indices into the hand vertices.

    With ``closed`` the faces must form a closed surface (every edge shared by
    exactly two faces), which inside tests need: seal MANO's open wrist first.
    """
    arr = np.asarray(faces)
    if arr.ndim != 2 or arr.shape[1] != 3 or len(arr) == 0 or not np.issubdtype(arr.dtype, np.integer):
        raise InputError(f"hand_faces must be a non-empty (F, 3) integer array, got {arr.shape} {arr.dtype}")
    arr = arr.astype(np.int64)
    if arr.min() < 0 or arr.max() >= num_vertices:
        raise InputError(f"hand_faces index vertices outside 0..{num_vertices - 1}")
    if closed and not trimesh.Trimesh(np.zeros((num_vertices, 3)), arr, process=False).is_watertight:
        raise InputError(
            "hand_faces do not form a closed surface; seal the open wrist (a fan of faces "
            "around the wrist ring) before measuring penetration or intersection"
        )
    return arr


def object_trimesh(obj_mesh: PartMesh) -> trimesh.Trimesh:
    """The object as a watertight ``trimesh.Trimesh`` in metres (faces in their order), checked as
    every mesh is (``geometry.validate.check_mesh``)."""
    if not isinstance(obj_mesh, PartMesh):
        raise InputError(f"obj_mesh must be a t2g_core PartMesh, got {type(obj_mesh).__name__}")
    return check_mesh(obj_mesh, watertight=True).to_trimesh()


def threshold(value: float, name: str) -> float:
    """A positive finite distance in metres."""
    val = float(value)
    if not np.isfinite(val) or val <= 0:
        raise InputError(f"{name} must be a positive distance in metres, got {value!r}")
    return val
