"""Per-object artefacts the metrics reuse across calls: one explicit cache, no global state.

Objects are keyed by the content of their vertices and faces, so two
``PartMesh`` objects with the same geometry share entries. Memory grows with
the objects and pitches seen (a 10 cm object at 1 mm pitch holds ~1 MB of
voxels); ``clear()`` drops everything, ``close()`` also deletes the convex
decomposition files. Use as a context manager to clean up.
"""
from __future__ import annotations

import contextlib
import hashlib
import tempfile
from pathlib import Path

import numpy as np
import trimesh

from t2g_core.geometry.inside import contains
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.metrics import validation
from t2g_core.metrics.convex_decomposition import VHACD_RESOLUTION, ConvexDecomposition, convex_decomposition
from t2g_core.metrics.proximity import DEFAULT_SPACING_M, SurfaceProximity
from t2g_core.metrics.voxels import FilledVoxels, filled_voxels


def mesh_key(obj_mesh: PartMesh) -> str:
    """A short content hash of the object's vertices and faces."""
    digest = hashlib.sha1(np.ascontiguousarray(obj_mesh.vertices, dtype=np.float64).tobytes())
    digest.update(np.ascontiguousarray(obj_mesh.faces, dtype=np.int64).tobytes())
    return digest.hexdigest()[:16]


class ObjectCache:
    """Lazily built, memoised per-object data: mesh, inside test, proximity, voxels, convex parts."""

    def __init__(self) -> None:
        self._store: dict[tuple, object] = {}
        self._workdir: tempfile.TemporaryDirectory | None = None

    def _get(self, obj_mesh: PartMesh, kind: str, param, build, *args, **kwargs):
        """The entry (object, kind, param), made by ``build(*args, **kwargs)`` on first use."""
        key = (mesh_key(obj_mesh), kind, param)
        if key not in self._store:
            self._store[key] = build(*args, **kwargs)
        return self._store[key]

    def mesh(self, obj_mesh: PartMesh) -> trimesh.Trimesh:
        """The checked, watertight object mesh (m)."""
        return self._get(obj_mesh, "mesh", None, validation.object_trimesh, obj_mesh)

    def inside(self, obj_mesh: PartMesh, points: np.ndarray) -> np.ndarray:
        """(N,) bool: which (N, 3) points (m) lie inside the object (Embree ray parity; the cached
        mesh keeps its ray accelerator)."""
        return contains(self.mesh(obj_mesh), points)

    def proximity(self, obj_mesh: PartMesh, spacing_m: float = DEFAULT_SPACING_M) -> SurfaceProximity:
        """Distance-threshold tests against the object surface."""
        mesh = self.mesh(obj_mesh)
        return self._get(
            obj_mesh, "proximity", spacing_m, SurfaceProximity, mesh.vertices, mesh.faces, spacing_m
        )

    def voxels(self, obj_mesh: PartMesh, pitch_m: float) -> FilledVoxels:
        """The object's filled voxel grid at ``pitch_m`` (m)."""
        return self._get(obj_mesh, "voxels", float(pitch_m), filled_voxels, self.mesh(obj_mesh), pitch_m)

    def convex_parts(self, obj_mesh: PartMesh, resolution: int = VHACD_RESOLUTION) -> ConvexDecomposition:
        """The object's VHACD decomposition, written once into this cache's temporary folder."""
        if self._workdir is None:
            self._workdir = tempfile.TemporaryDirectory(prefix="t2g_vhacd_")
        folder, name = Path(self._workdir.name), f"{mesh_key(obj_mesh)}_{int(resolution)}"
        mesh = self.mesh(obj_mesh)
        return self._get(
            obj_mesh, "convex", int(resolution), convex_decomposition, mesh, folder, name,
            resolution=resolution,
        )

    def clear(self) -> None:
        """Forget every entry (files stay until ``close``)."""
        self._store.clear()

    def close(self) -> None:
        """Forget every entry and delete the temporary files."""
        self.clear()
        if self._workdir is not None:
            self._workdir.cleanup()
            self._workdir = None

    def __enter__(self) -> "ObjectCache":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


@contextlib.contextmanager
def cache_or_temporary(cache: ObjectCache | None):
    """Yield ``cache``, or a fresh cache closed on exit when it is None."""
    if cache is not None:
        yield cache
        return
    with ObjectCache() as temporary:
        yield temporary
