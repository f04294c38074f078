"""Part labels of a dataset mesh: renumbered compactly, or taken from separate part meshes
(per-vertex labels become face labels with ``t2g_core.geometry.mesh_io.vertex_to_face_labels``)."""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import trimesh
from scipy.spatial import cKDTree

from t2g_core.errors import InputError


def compact_labels(labels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(labels renumbered 0..K-1 in increasing order of value, the K original values)."""
    values, index = np.unique(np.asarray(labels), return_inverse=True)
    return index.astype(np.int64).reshape(-1), values


def label_faces_by_nearest_part(vertices: np.ndarray, faces: np.ndarray,
                                parts: Sequence[tuple[np.ndarray, np.ndarray]], *,
                                samples_per_part: int = 20000, seed: int = 0) -> np.ndarray:
    """(F,) index into ``parts`` of the part surface nearest to each face's centroid.

    parts: ``[(vertices (V,3), faces (F,3))]`` in the same frame and units as the mesh
    (e.g. OakBase's part segments of that object). Each part is represented by its
    vertices, face centroids and ``samples_per_part`` area-uniform surface samples.
    """
    if not parts:
        raise InputError("no part meshes to take labels from")
    clouds, owners = [], []
    for k, (pv, pf) in enumerate(parts):
        part = trimesh.Trimesh(pv, pf, process=False)
        if len(part.faces) == 0:
            raise InputError(f"part {k} has no faces")
        samples, _ = trimesh.sample.sample_surface(part, samples_per_part, seed=seed)
        cloud = np.concatenate([part.vertices, part.triangles_center, samples])
        clouds.append(cloud)
        owners.append(np.full(len(cloud), k, dtype=np.int64))
    _, nearest = cKDTree(np.concatenate(clouds)).query(np.asarray(vertices)[np.asarray(faces)].mean(axis=1))
    return np.concatenate(owners)[nearest]
