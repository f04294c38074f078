"""Lay an object on a table in a random stable resting pose (objects are stored upright; this is a view).

The poses and their probabilities are ``geometry.views.stable_rest_rotations``
of the mesh's vertices about its centre of mass (uniform density): a mug lies
on its side or stands, a knife lies on either face, a bottle rolls onto its side.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from t2g_core.geometry import views
from t2g_core.geometry.part_mesh import PartMesh


def random_resting_pose(mesh: PartMesh, rng: np.random.Generator,
                        min_prob: float = 0.01) -> tuple[PartMesh, np.ndarray]:
    """``mesh`` (metres) in a stable resting pose drawn by its quasi-static probability, turned by a random
    angle about +z, lowest point on z = 0 and centre of mass above x = y = 0.

    Returns the posed mesh (labels, parts, category and family kept) and the
    (4, 4) rigid transform from the input frame to the posed one. Poses below
    ``min_prob`` are never drawn.
    """
    com = mesh.to_trimesh().center_mass
    rots, probs = views.stable_rest_rotations(mesh.vertices, com, min_prob)
    rot = views.random_rest_rotation(rots, probs, rng)
    moved = mesh.vertices @ rot.T
    shift = -np.array([*(rot @ com)[:2], moved[:, 2].min()])
    transform = np.eye(4)
    transform[:3, :3], transform[:3, 3] = rot, shift
    return dataclasses.replace(mesh, vertices=moved + shift), transform
