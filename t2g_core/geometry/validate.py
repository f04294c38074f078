"""Checks of user clouds and meshes, raising ``InputError`` with a message that says what to do.

Scale rules (metres): an object must span at least ``min_extent_m`` (5 mm) in
each of its three principal directions (else it is a point, a line or a
plane) and at most ``max_extent_m`` (2 m) along its longest; larger extents
that would fit after dividing by 100 or 1000 are reported as centimetres or millimetres
(``UnitError``), the unit that makes the object nearer a hand-held size first.
"""
from __future__ import annotations

import numpy as np
import trimesh

from t2g_core.errors import InputError
from t2g_core.geometry.part_mesh import PartMesh

MIN_EXTENT_M = 0.005
TYPICAL_EXTENT_M = 0.15  # a hand-held object's longest extent: the likelier unit lands nearer it
_UNITS = ((100.0, "centimetres", "cm"), (1000.0, "millimetres", "mm"))


class UnitError(InputError):
    """A cloud or mesh too large for metres that fits in ``unit`` ("cm" or "mm"), the likelier one."""

    def __init__(self, message: str, unit: str) -> None:
        super().__init__(message)
        self.unit = unit


def principal_extents(points: np.ndarray) -> np.ndarray:
    """(3,) extents (max - min) m of ``points`` (N,3) along their principal axes, largest first."""
    centred = points - points.mean(axis=0)
    # Principal axes from the 3x3 covariance: cheap for a million points.
    _, axes = np.linalg.eigh(centred.T @ centred)
    proj = centred @ axes[:, ::-1]
    return proj.max(axis=0) - proj.min(axis=0)


def _check_scale(points: np.ndarray, what: str, min_extent_m: float, max_extent_m: float) -> None:
    ext = principal_extents(points)
    if ext[0] > max_extent_m:
        fits = sorted((u for u in _UNITS if 4 * min_extent_m <= ext[0] / u[0] <= max_extent_m),
                      key=lambda u: abs(np.log(ext[0] / u[0] / TYPICAL_EXTENT_M)))
        if fits:
            (factor, unit, short), *other = fits
            also = f"; if it is in {other[0][1]}, divide by {other[0][0]:g}" if other else ""
            raise UnitError(f"{what} spans {ext[0]:.4g} units: looks like {unit} (a {ext[0] / factor * 100:.3g} cm "
                            f"object): divide by {factor:g} to get metres{also}", short)
        raise InputError(f"{what} spans {ext[0]:.3g} m, too large for a hand-held object (at most {max_extent_m:g} m); "
                         "crop it to the object (remove table, walls and background) and give coordinates in metres")
    if ext[0] < min_extent_m:
        raise InputError(f"{what} is degenerate: all points lie within {ext[0] * 1000:.2f} mm of each other "
                         f"(identical points, or a unit error); a hand-held object spans centimetres, in metres")
    if ext[1] < min_extent_m:
        raise InputError(f"{what} is degenerate: its points are collinear (width {ext[1] * 1000:.2f} mm "
                         f"< {min_extent_m * 1000:g} mm); give a cloud of the object's surface")
    if ext[2] < min_extent_m:
        raise InputError(f"{what} is degenerate: its points are (nearly) planar (thickness {ext[2] * 1000:.2f} mm "
                         f"< {min_extent_m * 1000:g} mm); give a cloud that covers the object in 3-D")


def check_points(
    points: np.ndarray,
    *,
    min_points: int = 100,
    max_points: int = 1_000_000,
    max_extent_m: float = 2.0,
    min_extent_m: float = MIN_EXTENT_M,
) -> np.ndarray:
    """The cloud as float64 (N,3) metres, rows with NaN/Inf dropped, or ``InputError``.

    Non-finite rows (depth-camera holes) are dropped when at least
    ``min_points`` finite points remain; otherwise the error says how many there were.
    """
    try:
        pts = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"points must be a numeric (N, 3) array in metres ({exc})") from exc
    if pts.ndim != 2 or pts.shape[1] != 3:
        hint = ""
        if pts.ndim == 2 and pts.shape[0] == 3 and pts.shape[1] != 3:
            hint = "; it looks transposed: pass points.T"
        elif pts.ndim == 2 and pts.shape[1] > 3:
            hint = "; keep only x, y, z: points[:, :3]"
        elif pts.ndim == 3 and pts.shape[-1] == 3:
            hint = "; an organised cloud: pass points.reshape(-1, 3)"
        raise InputError(f"points must have shape (N, 3), got {pts.shape}{hint}")
    if len(pts) == 0:
        raise InputError("the point cloud is empty; check the segmentation or crop that produced it")
    finite = np.all(np.isfinite(pts), axis=1)
    bad = int((~finite).sum())
    if bad:
        if finite.sum() < min_points:
            raise InputError(f"the cloud has {bad} of {len(pts)} points with NaN/Inf and only {int(finite.sum())} "
                             f"finite ones (need {min_points}); remove invalid depth pixels and capture more "
                             "of the object")
        pts = pts[finite]
    if len(pts) < min_points:
        raise InputError(f"the cloud has {len(pts)} points; at least {min_points} are needed: "
                         "capture more of the object")
    if len(pts) > max_points:
        raise InputError(f"the cloud has {len(pts)} points, more than {max_points}; downsample it "
                         "(e.g. a voxel grid of 2-5 mm) or crop it to the object")
    _check_scale(pts, "the point cloud", min_extent_m, max_extent_m)
    return pts


def check_mesh(
    mesh: PartMesh,
    *,
    watertight: bool = True,
    max_extent_m: float = 2.0,
    min_extent_m: float = MIN_EXTENT_M,
) -> PartMesh:
    """The mesh with float64 vertices and int64 faces, or ``InputError``.

    With ``watertight`` (needed by inside tests, SDFs and volumes) the mesh
    must be closed, manifold and have outward faces.
    """
    verts = np.asarray(mesh.vertices)
    faces = np.asarray(mesh.faces)
    if verts.ndim != 2 or verts.shape[1] != 3 or len(verts) == 0:
        raise InputError(f"mesh vertices must be a non-empty (V, 3) array, got {verts.shape}")
    if faces.ndim != 2 or faces.shape[1] != 3 or len(faces) == 0:
        raise InputError(f"mesh faces must be a non-empty (F, 3) array of triangles, got {faces.shape}; "
                         "triangulate polygons first (trimesh does this on load)")
    if not np.issubdtype(faces.dtype, np.integer):
        raise InputError(f"mesh faces must be integer vertex indices, got {faces.dtype}")
    bad = int((~np.all(np.isfinite(verts), axis=1)).sum())
    if bad:
        raise InputError(f"the mesh has {bad} vertices with NaN/Inf; repair or re-export it")
    if faces.min() < 0 or faces.max() >= len(verts):
        raise InputError(f"mesh faces index vertices {faces.min()}..{faces.max()} but there are {len(verts)}")
    verts = verts.astype(np.float64)
    faces = faces.astype(np.int64)
    labels = mesh.face_labels
    if labels is not None:
        labels = np.asarray(labels, dtype=np.int64)
        if labels.shape != (len(faces),):
            raise InputError(f"face_labels has shape {labels.shape}, expected ({len(faces)},)")
        if mesh.part_names and labels.max() >= len(mesh.part_names):
            raise InputError(f"face label {labels.max()} has no part name ({len(mesh.part_names)} names)")
    _check_scale(verts[np.unique(faces)], "the mesh", min_extent_m, max_extent_m)
    if watertight:
        tm = trimesh.Trimesh(verts, faces, process=False)
        edges = np.sort(tm.edges, axis=1)
        _, counts = np.unique(edges, axis=0, return_counts=True)
        open_edges, nonmanifold = int((counts == 1).sum()), int((counts > 2).sum())
        repair = ("repair it (trimesh.repair.fill_holes / fix_normals, or a manifold tool such as manifold3d), "
                  "or pass points sampled from its surface instead (--points)")
        if nonmanifold:
            raise InputError(f"the mesh is non-manifold: {nonmanifold} edges are shared by more than two faces; "
                             f"{repair}")
        if open_edges:
            raise InputError(f"the mesh is not watertight: {open_edges} open edges (holes); {repair}")
        if not tm.is_winding_consistent:
            raise InputError(f"the mesh's faces are not consistently oriented; {repair}")
        if tm.volume <= 0:
            raise InputError("the mesh's faces point inwards (negative volume); flip them with "
                             "trimesh.repair.fix_normals(mesh) or reverse each face's vertex order")
    return PartMesh(verts, faces, labels, tuple(mesh.part_names), mesh.category)
