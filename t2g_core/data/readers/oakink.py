"""Read OakInk shape data: whole object meshes, OakBase part segments, and MANO hand grasps.

Layout of the release (as its toolkit, oikit, reads it):

- ``OakBase/<category>/<object>/part_XX.ply`` with ``part_XX.json``
  (``{"name": <part name>, "attr": [...]}``): one mesh per part. Without the
  JSON, the part name comes from the file name (``part_02_handle.ply`` ->
  handle); names are mapped onto taxonomy part keys where they match.
- ``shape/OakInkObjectsV2/<name>/align/*.obj|ply``: the whole object mesh.
- ``shape/oakink_shape_v2/<category>/<object>/<sequence>/[<virtual object>/]
  hand_param.pkl``: ``{"pose": (48,), "shape": (10,), "tsl": (3,)}``. Pickles
  are read with ``safe_pickle`` (arrays and containers only); the same keys
  in ``.json`` or ``.npz`` files work too.

Frame: oikit centres each object mesh on its bounding-box centre and its
hand parameters live in that centred frame; ``read_oakink_object`` does the
same by default (``center=True``). Units: metres (``scale`` converts).
"""
from __future__ import annotations

import json
import re
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from t2g_core.data.readers.grasp_record import DEFAULT_KEYS, GraspRecord, grasp_from_mapping
from t2g_core.data.readers.labels import label_faces_by_nearest_part
from t2g_core.data.readers.mesh_files import load_mesh
from t2g_core.domain.part_names import category_key, part_key
from t2g_core.domain.safe_pickle import load_pickle
from t2g_core.errors import InputError
from t2g_core.geometry.part_mesh import PartMesh

MESH_SUFFIXES = (".ply", ".obj", ".off", ".stl")
GRASP_SUFFIXES = (".pkl", ".json", ".npz")


def _part_name(mesh_file: Path) -> str:
    """Name of a part: ``name`` of the JSON beside the mesh, else the file name without ``part_NN``."""
    info = mesh_file.with_suffix(".json")
    if info.is_file():
        try:
            name = json.loads(info.read_text()).get("name")
        except (json.JSONDecodeError, UnicodeDecodeError, AttributeError) as exc:
            raise InputError(f"{info}: expected a JSON object with a 'name' ({exc})") from exc
        if isinstance(name, str) and name.strip():
            return name
    stem = re.sub(r"^part[_\-\s]*\d*[_\-\s]*", "", mesh_file.stem, flags=re.IGNORECASE)
    return stem or mesh_file.stem


def read_oakbase_parts(part_dir: str | Path, *, category: str | None = None, scale: float = 1.0,
                       offset: np.ndarray | None = None) -> PartMesh:
    """One OakBase object's part meshes joined into one labelled PartMesh (not necessarily watertight).

    category: taxonomy key or dataset name; by default the parent folder's name.
    Parts with the same name share a label; labels follow the sorted file order.
    offset: (3,) metres subtracted from every vertex after scaling.
    """
    part_dir = Path(part_dir)
    if not part_dir.is_dir():
        raise InputError(f"OakBase part folder not found: {part_dir}")
    files = sorted(p for p in part_dir.iterdir() if p.suffix.lower() in MESH_SUFFIXES)
    if not files:
        raise InputError(f"{part_dir}: no part meshes ({', '.join(MESH_SUFFIXES)})")
    cat = category_key(category) or category_key(part_dir.parent.name)
    names: list[str] = []
    verts, faces, labels = [], [], []
    count = 0
    for f in files:
        v, fc = load_mesh(f, scale=scale)
        name = part_key(_part_name(f), cat)
        if name not in names:
            names.append(name)
        verts.append(v)
        faces.append(fc + count)
        labels.append(np.full(len(fc), names.index(name), dtype=np.int64))
        count += len(v)
    vertices = np.concatenate(verts)
    if offset is not None:
        vertices = vertices - np.asarray(offset, dtype=np.float64)
    return PartMesh(vertices, np.concatenate(faces), np.concatenate(labels), tuple(names), cat)


def read_oakink_object(mesh_path: str | Path, part_dir: str | Path | None = None, *,
                       category: str | None = None, scale: float = 1.0, center: bool = True) -> PartMesh:
    """An OakInk object mesh, with part labels moved onto its faces from OakBase parts when given.

    part_dir: the object's OakBase folder; each face takes the label of the
    nearest part surface. center: shift the mesh (and parts) so its bounding
    box is centred on the origin, the frame OakInk's grasps are given in.
    category: taxonomy key or dataset name (default: the part folder's parent name).
    """
    vertices, faces = load_mesh(mesh_path, scale=scale)
    offset = 0.5 * (vertices.min(0) + vertices.max(0)) if center else np.zeros(3)
    vertices = vertices - offset
    if part_dir is None:
        return PartMesh(vertices, faces, None, (), category_key(category))
    parts = read_oakbase_parts(part_dir, category=category, scale=scale, offset=offset)
    segments = [(parts.vertices, parts.faces[parts.face_labels == k]) for k in range(len(parts.part_names))]
    labels = label_faces_by_nearest_part(vertices, faces, segments)
    return PartMesh(vertices, faces, labels, parts.part_names, parts.category)


def read_oakink_grasp(path: str | Path, *, keys: Mapping[str, Sequence[str]] | None = None) -> GraspRecord:
    """The MANO grasp in an OakInk ``hand_param`` file (.pkl read safely, .json or .npz).

    keys: aliases per field (see ``grasp_record.grasp_from_mapping``); OakInk's
    own are ``pose``, ``shape`` and ``tsl``. Other numeric entries go to ``extras``.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"grasp file not found: {path}")
    suffix = path.suffix.lower()
    if suffix == ".pkl":
        data = load_pickle(path)
    elif suffix == ".json":
        try:
            data = json.loads(path.read_text())
        except (json.JSONDecodeError, UnicodeDecodeError) as exc:
            raise InputError(f"{path}: not valid JSON ({exc})") from exc
    elif suffix == ".npz":
        try:
            with np.load(path, allow_pickle=False) as npz:
                data = {k: npz[k] for k in npz.files}
        except ValueError as exc:  # object arrays need pickle, which is refused here
            raise InputError(f"{path}: unreadable npz without pickle ({exc})") from exc
    else:
        raise InputError(f"{path}: grasp files must be {', '.join(GRASP_SUFFIXES)}")
    record = grasp_from_mapping(data, keys=keys, source=path)
    if not record.has_mano():
        raise InputError(f"{path}: no MANO pose, shape and translation found (keys: {', '.join(map(str, data))}); "
                         "pass keys= to name them")
    used = {key for aliases in {**DEFAULT_KEYS, **(dict(keys) if keys else {})}.values() for key in aliases}
    record.extras = {k: np.asarray(v) for k, v in data.items() if k not in used
                     and isinstance(v, (int, float, list, np.ndarray)) and not isinstance(v, bool)}
    return record


def find_oakink_grasps(root: str | Path) -> list[Path]:
    """Every ``hand_param`` file (.pkl, .json, .npz) under an OakInk shape folder, sorted."""
    root = Path(root)
    if not root.is_dir():
        raise InputError(f"OakInk folder not found: {root}")
    return sorted(p for p in root.rglob("hand_param.*") if p.suffix.lower() in GRASP_SUFFIXES)
