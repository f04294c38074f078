"""Read AffordPose samples (Jian et al., ICCV 2023): an object with affordance-labelled vertices and one hand.

Layout: ``AffordPose/<class>/<object id>/<object id>_<affordance>/<n>.json``.
Keys read from each JSON object (``keys=`` renames any of them):

- ``object_mesh``: the object as OBJ lines; each ``v`` line ends with the
  vertex's affordance label (``AFFORDANCE_NAMES``). A separate OBJ file in
  the same format can be given instead (``obj_path``).
- ``class_name``, ``afford_name``: object class and the sample's affordance.
- ``rhand_mesh``: the hand as OBJ lines, metres.
- MANO parameters, when a file has them, by the aliases of
  ``grasp_record.DEFAULT_KEYS`` (AffordPose itself stores GraspIt joint
  values instead).
- Kept as-is in ``GraspRecord.extras``: ``dofs`` (GraspIt joint values),
  ``rhand_trans`` (palm position, GraspIt millimetres), ``rhand_quat``
  (palm rotation, w x y z), ``trans_obj``, ``quat_obj`` (object pose; the
  object mesh is read in its own frame and not moved).

Labels become per-face part labels by a vote of each face's vertices. A part
is named by ``part_map[class][label]`` when known, else ``part_<label>``.
"""
from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from t2g_core.data.readers.grasp_record import GraspRecord, grasp_from_mapping
from t2g_core.data.readers.labels import compact_labels
from t2g_core.data.readers.mesh_files import check_size
from t2g_core.domain.part_names import category_key, snake
from t2g_core.errors import InputError
from t2g_core.geometry.mesh_io import vertex_to_face_labels
from t2g_core.geometry.obj_text import ObjMesh, parse_obj
from t2g_core.geometry.part_mesh import PartMesh

# Vertex label -> affordance, as AffordPose's own part-splitting script names them (in snake_case).
AFFORDANCE_NAMES: dict[int, str] = {0: "no_affordance", 1: "handle_grasp", 3: "press", 4: "lift",
                                    5: "wrap_grasp", 6: "twist", 7: "support", 8: "pull", 9: "lever"}

# class -> {vertex label -> taxonomy part}; only pairings whose meaning is unambiguous.
DEFAULT_PART_MAP: dict[str, dict[int, str]] = {
    "mug": {1: "handle", 5: "body"},
    "bottle": {5: "body", 6: "cap"},
    "knife": {1: "handle"},
    "scissors": {1: "handles"},
    "pump_dispenser": {3: "pump_head", 5: "body"},
    "frying_pan": {1: "handle"},
}

DEFAULT_KEYS: dict[str, str] = {"object_mesh": "object_mesh", "class_name": "class_name",
                                "afford_name": "afford_name", "hand_mesh": "rhand_mesh"}
EXTRA_KEYS = ("dofs", "rhand_trans", "rhand_quat", "trans_obj", "quat_obj")


@dataclass
class AffordPoseSample:
    """One AffordPose sample.

    object: the labelled object mesh (metres, the file's object frame).
    grasp: the hand (mesh, any MANO parameters, GraspIt extras).
    class_name: the file's class; affordance: the sample's affordance name or None.
    part_affordances: the affordance name of each part index of ``object``.
    """

    object: PartMesh
    grasp: GraspRecord
    class_name: str | None
    affordance: str | None
    part_affordances: tuple[str, ...]
    source: Path


def find_affordpose_files(root: str | Path) -> list[Path]:
    """Every sample JSON under an AffordPose folder, sorted."""
    root = Path(root)
    if not root.is_dir():
        raise InputError(f"AffordPose folder not found: {root}")
    return sorted(root.rglob("*.json"))


def read_affordpose(json_path: str | Path, obj_path: str | Path | None = None, *,
                    keys: Mapping[str, str] | None = None,
                    mano_keys: Mapping[str, Sequence[str]] | None = None,
                    part_map: Mapping[str, Mapping[int, str]] | None = None,
                    scale: float = 1.0) -> AffordPoseSample:
    """Read one AffordPose sample.

    obj_path: an OBJ with labelled vertices to use instead of the JSON's object mesh.
    keys: overrides of ``DEFAULT_KEYS`` (field -> JSON key); mano_keys: aliases per
    MANO field (see ``grasp_record.grasp_from_mapping``). part_map: overrides of
    ``DEFAULT_PART_MAP`` by taxonomy category. scale: multiplies object and hand
    vertices (AffordPose JSON meshes are in metres).
    Raises InputError for missing files, malformed JSON or OBJ data.
    """
    json_path = Path(json_path)
    if not json_path.is_file():
        raise InputError(f"AffordPose sample not found: {json_path}")
    try:
        data = json.loads(json_path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{json_path}: not valid JSON ({exc})") from exc
    if not isinstance(data, dict):
        raise InputError(f"{json_path}: expected a JSON object at the top level")
    k = {**DEFAULT_KEYS, **(dict(keys) if keys else {})}

    if obj_path is not None:
        obj_path = Path(obj_path)
        if not obj_path.is_file():
            raise InputError(f"object OBJ not found: {obj_path}")
        obj = _parse(obj_path.read_text(), str(obj_path))
    elif k["object_mesh"] in data:
        obj = _parse(_obj_lines(data[k["object_mesh"]], json_path, k["object_mesh"]), f"{json_path}:object")
    else:
        raise InputError(f"{json_path}: no {k['object_mesh']!r} key; pass obj_path= or keys={{'object_mesh': ...}}")
    if obj.vertex_labels is None:
        raise InputError(f"{json_path}: the object's 'v' lines carry no part label (expected 'v x y z label')")

    class_name = data.get(k["class_name"])
    category = category_key(class_name) if isinstance(class_name, str) else None
    names_by_label = {**DEFAULT_PART_MAP, **(dict(part_map) if part_map else {})}.get(category, {})
    face_raw = vertex_to_face_labels(obj.faces, obj.vertex_labels)
    face_labels, values = compact_labels(face_raw)
    part_names = tuple(names_by_label.get(int(v), f"part_{int(v)}") for v in values)
    vertices = obj.vertices * scale
    check_size(vertices, str(json_path))
    mesh = PartMesh(vertices, obj.faces, face_labels, part_names, category)

    grasp = grasp_from_mapping(data, keys=mano_keys, source=json_path)
    if k["hand_mesh"] in data:
        hand = _parse(_obj_lines(data[k["hand_mesh"]], json_path, k["hand_mesh"]), f"{json_path}:hand")
        grasp.hand_vertices, grasp.hand_faces = hand.vertices * scale, hand.faces
    grasp.extras = {key: _numeric(data[key]) for key in EXTRA_KEYS if key in data}
    affordance = data.get(k["afford_name"])
    return AffordPoseSample(
        object=mesh, grasp=grasp, class_name=class_name if isinstance(class_name, str) else None,
        affordance=snake(affordance) if isinstance(affordance, str) else None,
        part_affordances=tuple(AFFORDANCE_NAMES.get(int(v), f"label_{int(v)}") for v in values),
        source=json_path)


def _numeric(value):
    """``value`` as a float64 array when it is numeric, else unchanged."""
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        return value


def _parse(lines, where: str) -> ObjMesh:
    """``parse_obj`` of an AffordPose mesh, which must have vertices and faces."""
    obj = parse_obj(lines, where)
    if not len(obj.vertices) or not len(obj.faces):
        raise InputError(f"{where}: needs 'v' and 'f' lines; found {len(obj.vertices)} vertices and "
                         f"{len(obj.faces)} faces")
    return obj


def _obj_lines(value, path: Path, key: str) -> list[str] | str:
    """A JSON value holding OBJ text: a list of lines or one string."""
    if isinstance(value, str) or (isinstance(value, list) and all(isinstance(x, str) for x in value)):
        return value
    raise InputError(f"{path}: {key!r} should be OBJ text (a list of 'v ...'/'f ...' lines)")
