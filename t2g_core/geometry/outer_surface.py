"""The outer surface of a mesh made of several closed bodies that overlap or touch.

CAD and game assets often build an object from pieces pushed into each other
(a handle into a mug's wall, a cap onto a neck). Sampled as they are, such a
mesh yields points on the faces buried inside the other pieces, which no
camera sees and the networks never met in training. Their boolean union
(manifold3d through trimesh) keeps only what can be seen from outside.
"""
from __future__ import annotations

import numpy as np
import trimesh

from t2g_core.geometry.part_mesh import PartMesh


def outer_surface(mesh: PartMesh) -> PartMesh:
    """``mesh`` as the union of its bodies (metres, same frame), each new face labelled as the
    input face it lies on. A mesh of one body, or with a body that is not closed (no inside to
    bury faces in), comes back unchanged."""
    whole = trimesh.Trimesh(mesh.vertices, mesh.faces, process=True)  # pieces share no vertices
    if not whole.is_watertight:  # closed pieces together are closed; one open piece is not
        return mesh
    bodies = whole.split(only_watertight=False)
    if len(bodies) < 2:
        return mesh
    union = trimesh.boolean.union(bodies, engine="manifold")
    labels = None
    if mesh.face_labels is not None:
        _, _, face = trimesh.proximity.closest_point(mesh.to_trimesh(), union.triangles_center)
        labels = np.asarray(mesh.face_labels, dtype=np.int64)[face]
    return PartMesh(np.asarray(union.vertices, dtype=np.float64), np.asarray(union.faces, dtype=np.int64),
                    labels, mesh.part_names, mesh.category, mesh.family)
