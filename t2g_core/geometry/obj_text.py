"""Parse Wavefront OBJ text with what general mesh loaders drop: groups and per-vertex part labels.

``o``/``g`` lines name groups (each face belongs to the group named last
before it), and a 4th number on every ``v`` line, when integral, is a part
label (AffordPose writes ``v x y z label``; trimesh would read it as a
homogeneous weight). Supported: ``v`` and ``f`` lines (``i``, ``i/t``,
``i//n``, ``i/t/n``; negative indices count back from the vertices defined so
far; polygons are fanned into triangles, in the file's face order); other
lines are ignored.
"""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from t2g_core.errors import InputError


@dataclass
class ObjMesh:
    """vertices (V, 3) float64 in the file's units; faces (F, 3) int64 (F may be 0); vertex_labels
    (V,) int64 or None; face_groups (F,) int64 index into group_names (-1: before any group)."""

    vertices: np.ndarray
    faces: np.ndarray
    vertex_labels: np.ndarray | None
    face_groups: np.ndarray
    group_names: tuple[str, ...]


def parse_obj(lines: str | Iterable[str], where: str = "OBJ data") -> ObjMesh:
    """The mesh of OBJ text (the whole text or its lines, e.g. a JSON list of ``"v ...\\n"`` strings).

    Vertex labels are there when every ``v`` line carries exactly 4 numbers with an integral 4th.
    Raises InputError naming ``where`` for malformed lines or out-of-range indices.
    """
    if isinstance(lines, str):
        lines = lines.splitlines()
    v_rows: list[list[str]] = []
    f_rows: list[tuple[int, list[str], int, int]] = []  # line number, tokens, vertices so far, group
    groups: list[str] = []
    group = -1
    for number, line in enumerate(lines, 1):
        if not isinstance(line, str):
            raise InputError(f"{where}: cannot parse OBJ: line {number} is not text")
        tokens = line.split()
        if not tokens:
            continue
        if tokens[0] == "v":
            v_rows.append(tokens[1:])
        elif tokens[0] == "f":
            f_rows.append((number, tokens[1:], len(v_rows), group))
        elif tokens[0] in ("o", "g"):
            name = " ".join(tokens[1:]) or "default"
            if name not in groups:
                groups.append(name)
            group = groups.index(name)
    vertices, labels = _vertices(v_rows, where)
    faces, face_groups = _faces(f_rows, len(vertices), where)
    return ObjMesh(vertices, faces, labels, face_groups, tuple(groups))


def _vertices(rows: list[list[str]], where: str) -> tuple[np.ndarray, np.ndarray | None]:
    if not rows:
        return np.zeros((0, 3)), None
    widths = {len(t) for t in rows}
    width = min(widths)
    if width < 3:
        raise InputError(f"{where}: cannot parse OBJ: a vertex needs 3 coordinates")
    try:
        values = np.array([t[:4] if width >= 4 else t[:3] for t in rows], dtype=np.float64)
    except ValueError as exc:
        raise InputError(f"{where}: cannot parse OBJ: a 'v' line holds a non-number ({exc}); export it again "
                         "as a triangulated OBJ") from exc
    vertices = values[:, :3]
    if not np.all(np.isfinite(vertices)):
        raise InputError(f"{where}: vertices contain NaN or Inf")
    labels = None
    if widths == {4} and np.all(values[:, 3] == np.round(values[:, 3])):
        labels = values[:, 3].astype(np.int64)
    return vertices, labels


def _faces(rows: list[tuple[int, list[str], int, int]], n: int, where: str) -> tuple[np.ndarray, np.ndarray]:
    """Triangles (F, 3) in file order and their groups (F,), from the face rows."""
    by_size: dict[int, list[int]] = {}
    for r, (number, tokens, _, _) in enumerate(rows):
        if len(tokens) < 3:
            raise InputError(f"{where}: cannot parse OBJ: line {number}: a face needs at least 3 vertices")
        by_size.setdefault(len(tokens), []).append(r)
    tris, keys, tri_groups = [], [], []
    for size, members in by_size.items():
        try:
            idx = np.array([t.split("/", 1)[0] for r in members for t in rows[r][1]],
                           dtype=np.int64).reshape(-1, size)
        except ValueError as exc:
            raise InputError(f"{where}: cannot parse OBJ: bad face index ({exc})") from exc
        so_far = np.array([rows[r][2] for r in members], dtype=np.int64)[:, None]
        idx = np.where(idx < 0, idx + so_far, idx - 1)  # OBJ counts from 1; negatives count back
        if idx.min() < 0 or idx.max() >= n:
            raise InputError(f"{where}: a face index lies outside 1..{n}: it names a vertex that does not exist")
        fan = np.arange(1, size - 1)  # polygon (i0, i1, ..., ik) -> triangles (i0, ij, ij+1)
        tris.append(np.stack([np.repeat(idx[:, :1], size - 2, axis=1), idx[:, fan], idx[:, fan + 1]],
                             axis=2).reshape(-1, 3))
        keys.append((np.asarray(members)[:, None] * 1_000_000 + fan[None, :] - 1).reshape(-1))
        tri_groups.append(np.repeat([rows[r][3] for r in members], size - 2))
    if not tris:
        return np.zeros((0, 3), dtype=np.int64), np.zeros(0, dtype=np.int64)
    order = np.argsort(np.concatenate(keys), kind="stable")  # back to the file's face order
    return np.concatenate(tris)[order], np.concatenate(tri_groups).astype(np.int64)[order]
