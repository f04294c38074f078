"""A triangle mesh with named parts: the object type shared by data, metrics and the pipeline."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class PartMesh:
    """A triangle mesh in metres with an optional part label per face.

    vertices: (V, 3) float64, metres.
    faces: (F, 3) int64 vertex indices, counter-clockwise seen from outside.
    face_labels: (F,) int64 index into ``part_names`` or None when unlabelled.
    part_names: part keys (``t2g_core.domain.taxonomy``), one per label index.
    category: category key or None.
    family: the design within the category (``t2g_core.data.objects``) or None.
    """

    vertices: np.ndarray
    faces: np.ndarray
    face_labels: np.ndarray | None = None
    part_names: tuple[str, ...] = ()
    category: str | None = None
    family: str | None = None

    def to_trimesh(self):
        """The mesh as a ``trimesh.Trimesh`` (no processing, so faces keep their order)."""
        import trimesh

        return trimesh.Trimesh(self.vertices, self.faces, process=False)
