"""Join labelled solids into one watertight ``PartMesh`` with a part label on every face.

manifold3d keeps, for every output triangle, the id of the input solid it came
from (``as_original`` gives a solid a fresh id), so labels survive unions and
differences exactly, with no nearest-part guessing.
"""
from __future__ import annotations

import numpy as np
from manifold3d import Manifold

from t2g_core.domain.taxonomy import CATEGORY_BY_KEY
from t2g_core.geometry.part_mesh import PartMesh


class PartAssembler:
    """Tags solids with the parts of one category, then turns the joined solid into a PartMesh."""

    def __init__(self, category: str):
        self.category = category
        self.part_names = CATEGORY_BY_KEY[category].parts
        self._label_of_id: dict[int, int] = {}

    def tag(self, part: str, solid: Manifold) -> Manifold:
        """``solid`` with a fresh id whose triangles will be labelled ``part``.

        Tag a part's solid once it is complete (after its own booleans): tagging
        forgets earlier ids. A cutter tagged with a part labels the faces it cuts.
        """
        if part not in self.part_names:
            raise KeyError(f"{self.category!r} has no part {part!r}; parts: {self.part_names}")
        if solid.is_empty():
            raise ValueError(f"{self.category}: the solid for part {part!r} is empty (bad parameters)")
        tagged = solid.as_original()
        self._label_of_id[tagged.original_id()] = self.part_names.index(part)
        return tagged

    def build(self, solid: Manifold) -> PartMesh:
        """The joined ``solid`` as a PartMesh, shifted so its lowest point is at z = 0.

        Raises ValueError when the solid is empty, falls apart into several
        bodies, or holds triangles from an untagged solid (generator bugs).
        """
        bodies = len(solid.decompose())
        if bodies != 1:
            raise ValueError(f"{self.category}: the joined solid has {bodies} bodies, expected one")
        mesh = solid.to_mesh64()
        vertices = np.array(mesh.vert_properties, dtype=np.float64)[:, :3].copy()
        faces = np.array(mesh.tri_verts, dtype=np.int64)
        run_ids = np.asarray(mesh.run_original_id, dtype=np.int64)
        run_tris = np.diff(np.asarray(mesh.run_index, dtype=np.int64)) // 3  # run_index counts tri_verts entries
        unknown = set(run_ids.tolist()) - self._label_of_id.keys()
        if unknown:
            raise ValueError(f"{self.category}: triangles from untagged solids {sorted(unknown)}")
        run_labels = np.array([self._label_of_id[i] for i in run_ids.tolist()], dtype=np.int64)
        labels = np.repeat(run_labels, run_tris)
        vertices[:, 2] -= vertices[:, 2].min()
        return PartMesh(vertices, faces, labels, tuple(self.part_names), self.category)
