"""Read and write part-labelled meshes and point clouds (OBJ, PLY, STL, GLB/GLTF; .npy clouds).

Units are whatever the file holds (metres expected; ``validate.check_mesh`` /
``check_points`` catch millimetres). Part labels come from, in order:
1. a sidecar JSON ``<file>.parts.json`` (``mug.ply.parts.json``, or
   ``mug.parts.json``) with ``{"part_names": [...], "category": ..., "face_labels": [...]}``
   (``face_labels`` optional; names and category apply to whatever labels are found);
2. a PLY face property ``label`` or ``part`` (per face);
3. per-vertex labels: a PLY vertex property ``label``/``part``, or an OBJ
   ``v x y z label`` fourth number (as AffordPose writes it), turned into
   per-face labels by majority over each face's three vertices;
4. groups: OBJ ``o``/``g`` names, or the geometries of a multi-geometry
   GLB/GLTF scene, each becoming one part named after it.
Labels without names are named ``part_0``, ``part_1``, ...
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import trimesh

from t2g_core.domain.part_names import part_key as taxonomy_part_key
from t2g_core.errors import InputError
from t2g_core.geometry.obj_text import parse_obj
from t2g_core.geometry.part_mesh import PartMesh

MESH_SUFFIXES = (".obj", ".ply", ".stl", ".glb", ".gltf")
POINT_SUFFIXES = (".npy", ".ply")
LABEL_PROPERTIES = ("label", "part", "labels", "part_id")


def sidecar_path(path: str | Path) -> Path:
    """Where ``save_mesh`` writes the part names of ``path``: ``<name><ext>.parts.json``."""
    path = Path(path)
    return path.with_name(path.name + ".parts.json")


def part_key(name: str) -> str:
    """A group name as a part key: the taxonomy's key it names ('Pump Head' -> 'pump_head',
    ``t2g_core.domain.part_names.part_key``), else the name in snake_case ('part' when empty)."""
    return taxonomy_part_key(name) or "part"


def vertex_to_face_labels(faces: np.ndarray, vertex_labels: np.ndarray) -> np.ndarray:
    """(F,) face labels by majority of each face's vertex labels (ties of three: the first vertex)."""
    a, b, c = np.asarray(vertex_labels, dtype=np.int64)[faces].T
    return np.where(b == c, b, a)  # a wins when a==b or a==c or all differ


def _read_sidecar(path: Path) -> dict:
    for cand in (sidecar_path(path), path.with_suffix(".parts.json")):
        if cand.is_file():
            try:
                data = json.loads(cand.read_text())
            except (json.JSONDecodeError, UnicodeDecodeError) as exc:
                raise InputError(f"{cand}: not valid JSON ({exc}); "
                                 "expected {'part_names': [...], 'category': ...}") from exc
            if not isinstance(data, dict) or not isinstance(data.get("part_names", []), list):
                raise InputError(f"{cand}: expected an object with a 'part_names' list")
            return data
    return {}


def _ply_property(raw: dict, element: str, length: int, path: Path) -> np.ndarray | None:
    """A label property of a PLY element (structured array, or a dict when faces mix polygon sizes)."""
    data = raw.get(element, {}).get("data")
    names = data.keys() if isinstance(data, dict) else (getattr(getattr(data, "dtype", None), "names", None) or ())
    for prop in LABEL_PROPERTIES:
        if prop in names:
            values = np.asarray(data[prop]).astype(np.int64).reshape(-1)
            if len(values) != length:  # trimesh regroups split polygons, so labels cannot follow them
                raise InputError(f"{path}: {len(values)} {element} labels for {length} triangles; the file has "
                                 "polygon faces: triangulate it (keeping the labels) and save it again")
            return values
    return None


def _welded(mesh: trimesh.Trimesh) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and faces with coincident vertices merged, faces in their order.

    STL is a triangle soup and glTF splits vertices at normal/UV seams or parts;
    merging makes closed surfaces watertight again (needed by SDF and inside tests).
    """
    mesh = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
    mesh.merge_vertices(merge_tex=True, merge_norm=True)
    return np.asarray(mesh.vertices), np.asarray(mesh.faces)


def _load_trimesh(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, list[str]]:
    """Vertices, faces, face labels or None, group names, for PLY/STL/GLB/GLTF via trimesh."""
    try:
        loaded = trimesh.load(str(path), process=False)
    except Exception as exc:  # trimesh raises many types for broken files
        raise InputError(f"{path}: cannot read mesh ({type(exc).__name__}: {exc})") from exc
    if isinstance(loaded, trimesh.Scene):
        parts = []
        for node in loaded.graph.nodes_geometry:
            transform, geom_name = loaded.graph[node]
            geom = loaded.geometry[geom_name]
            if isinstance(geom, trimesh.Trimesh) and len(geom.faces):
                parts.append((node, geom.copy().apply_transform(transform)))  # node names are the ones users see
        if not parts:
            raise InputError(f"{path}: the scene holds no triangle mesh")
        if len(parts) == 1:
            return (*_welded(parts[0][1]), None, [])
        offsets = np.cumsum([0] + [len(m.vertices) for _, m in parts])
        joined = trimesh.Trimesh(np.concatenate([m.vertices for _, m in parts]),
                                 np.concatenate([m.faces + o for (_, m), o in zip(parts, offsets)]), process=False)
        labels = np.concatenate([np.full(len(m.faces), i) for i, (_, m) in enumerate(parts)])
        return (*_welded(joined), labels, [n for n, _ in parts])
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise InputError(f"{path}: holds no triangles (a point cloud? use load_points / --points)")
    if path.suffix.lower() in (".stl", ".glb", ".gltf"):
        verts, faces = _welded(loaded)
    else:
        verts, faces = np.asarray(loaded.vertices), np.asarray(loaded.faces)
    raw = loaded.metadata.get("_ply_raw", {})  # trimesh keeps every PLY property here
    labels = _ply_property(raw, "face", len(faces), path)
    if labels is None:
        vlabels = _ply_property(raw, "vertex", len(verts), path)
        if vlabels is not None:
            labels = vertex_to_face_labels(faces, vlabels)
    return verts, faces, labels, []


def load_mesh(path: str | Path) -> PartMesh:
    """Read a triangle mesh with its part labels (see the module docstring for where labels come from)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if path.is_dir():
        raise InputError(f"{path}: a folder; give a mesh file ({', '.join(MESH_SUFFIXES)})")
    if suffix not in MESH_SUFFIXES:
        raise InputError(f"{path}: unsupported mesh format {suffix!r}; use one of {', '.join(MESH_SUFFIXES)}")
    if not path.is_file():
        raise InputError(f"{path}: no such file")
    names: list[str] = []
    if suffix == ".obj":
        obj = parse_obj(path.read_text(errors="replace"), str(path))
        verts, faces, vlabels, groups, group_names = (obj.vertices, obj.faces, obj.vertex_labels, obj.face_groups,
                                                      obj.group_names)
        if vlabels is not None:
            labels = vertex_to_face_labels(faces, vlabels) if len(faces) else np.zeros(0, np.int64)
        elif len(np.unique(groups[groups >= 0])) > 1:  # one group is just the object's name, not parts
            used = np.unique(groups[groups >= 0])
            remap = np.full(len(group_names), -1)
            remap[used] = np.arange(len(used))
            labels = np.where(groups >= 0, remap[np.maximum(groups, 0)], -1)
            names = [group_names[i] for i in used]
        else:
            labels = None
        if len(faces) == 0:
            raise InputError(f"{path}: holds no faces (a point cloud? use load_points / --points)")
    else:
        verts, faces, labels, names = _load_trimesh(path)
    side = _read_sidecar(path)
    if "face_labels" in side:
        labels = np.asarray(side["face_labels"], dtype=np.int64).reshape(-1)
        if len(labels) != len(faces):
            raise InputError(f"{sidecar_path(path).name}: {len(labels)} face_labels for {len(faces)} faces")
    names = [part_key(n) for n in names]
    if side.get("part_names"):
        side_names = [part_key(str(n)) for n in side["part_names"]]
        if names and labels is not None and "face_labels" not in side:
            # Labels came from named groups: put them in the sidecar's order.
            missing = sorted(set(names) - set(side_names))
            if missing:
                raise InputError(f"{path}: groups {missing} are not in the sidecar's part_names {side_names}")
            labels = np.where(labels >= 0, np.asarray([side_names.index(n) for n in names])[np.maximum(labels, 0)], -1)
        names = side_names
    if labels is not None:
        top = int(labels.max()) if len(labels) else -1
        if names and top >= len(names):
            raise InputError(f"{path}: label {top} but only {len(names)} part names; fix the .parts.json sidecar")
        names = names or [f"part_{k}" for k in range(top + 1)]
    category = side.get("category")
    return PartMesh(
        vertices=np.ascontiguousarray(verts, dtype=np.float64),
        faces=np.ascontiguousarray(faces, dtype=np.int64),
        face_labels=labels,
        part_names=tuple(names) if labels is not None else (),
        category=str(category) if category is not None else None,
    )


def write_obj(mesh: PartMesh, path: Path) -> None:
    """OBJ with one ``o`` group per part (faces reordered by part); unlabelled faces come first, ungrouped."""
    lines = ["# written by t2g_core.geometry.mesh_io"]
    # formatted from Python numbers: numpy scalars format the same text several times slower
    lines += [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in np.asarray(mesh.vertices, np.float64).tolist()]
    faces1 = mesh.faces + 1
    if mesh.face_labels is None:
        lines += [f"f {a} {b} {c}" for a, b, c in faces1.tolist()]
    else:
        for k in np.unique(mesh.face_labels):
            if k >= 0:
                lines.append(f"o {mesh.part_names[k] if k < len(mesh.part_names) else f'part_{k}'}")
            lines += [f"f {a} {b} {c}" for a, b, c in faces1[mesh.face_labels == k].tolist()]
    path.write_text("\n".join(lines) + "\n")


def save_mesh(mesh: PartMesh, path: str | Path) -> Path:
    """Write ``mesh`` with its labels: PLY face property ``label`` (int32), OBJ ``o`` groups, GLB one
    geometry per part; STL keeps labels in the sidecar only. Always writes the sidecar
    ``<file>.parts.json`` (part names, category; ``face_labels`` for STL). Returns ``path``.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".obj", ".ply", ".stl", ".glb"):
        raise InputError(f"{path}: cannot write {suffix!r}; use .ply, .obj, .stl or .glb")
    path.parent.mkdir(parents=True, exist_ok=True)
    labels = mesh.face_labels
    side: dict = {"part_names": list(mesh.part_names), "category": mesh.category}
    tm = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
    if suffix == ".ply":
        if labels is not None:
            tm.face_attributes["label"] = labels.astype(np.int32)  # int64 is not a standard PLY type
        path.write_bytes(trimesh.exchange.ply.export_ply(tm, encoding="binary"))
    elif suffix == ".obj":
        write_obj(mesh, path)
    elif suffix == ".stl":
        tm.export(str(path))
        if labels is not None:
            side["face_labels"] = labels.tolist()
    else:
        scene = trimesh.Scene()
        if labels is None:
            scene.add_geometry(tm, geom_name="mesh")
        else:
            for k in np.unique(labels):
                sub = tm.submesh([np.flatnonzero(labels == k)], append=True)
                name = mesh.part_names[k] if 0 <= k < len(mesh.part_names) else f"part_{k}"
                scene.add_geometry(sub, geom_name=name, node_name=name)
        path.write_bytes(scene.export(file_type="glb"))
    sidecar_path(path).write_text(json.dumps(side, indent=1))
    return path


def load_points(path: str | Path) -> np.ndarray:
    """(N, 3) float64 points from a ``.npy`` (N,3) array or a point-cloud ``.ply`` (a PLY with faces is
    a mesh, whose vertices are no sample of its surface: InputError pointing to ``load_mesh``)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if path.is_dir():
        raise InputError(f"{path}: a folder; give a point file (.npy (N,3) or .ply)")
    if suffix not in POINT_SUFFIXES:
        raise InputError(f"{path}: unsupported point format {suffix!r}; use .npy (N,3) or .ply")
    if not path.is_file():
        raise InputError(f"{path}: no such file")
    if suffix == ".npy":
        try:
            pts = np.load(path, allow_pickle=False)
        except (ValueError, OSError) as exc:
            raise InputError(f"{path}: not a plain numpy array file ({exc}); save with np.save(path, points)") from exc
    else:
        try:
            loaded = trimesh.load(str(path), process=False)
        except Exception as exc:
            raise InputError(f"{path}: cannot read PLY ({type(exc).__name__}: {exc})") from exc
        if isinstance(loaded, trimesh.Scene):
            loaded = loaded.to_geometry() if hasattr(loaded, "to_geometry") else loaded.dump(concatenate=True)
        faces = getattr(loaded, "faces", None)
        if faces is not None and len(faces):
            raise InputError(f"{path}: a triangle mesh ({len(faces):,} faces), not a point cloud: its vertices do "
                             f"not cover its surface; load it as a mesh (--mesh), which samples the surface")
        pts = np.asarray(getattr(loaded, "vertices", np.zeros((0, 3))))
    if pts.ndim == 2 and pts.shape[0] == 3 and pts.shape[1] > 3 and np.issubdtype(pts.dtype, np.number):
        raise InputError(f"{path}: a (3, {pts.shape[1]}) array: it looks transposed; save points.T, one row per point")
    if pts.ndim != 2 or pts.shape[1] != 3 or not np.issubdtype(pts.dtype, np.number):
        raise InputError(f"{path}: expected an (N, 3) numeric array of points in metres, got {pts.shape} {pts.dtype}")
    return np.asarray(pts, dtype=np.float64)
