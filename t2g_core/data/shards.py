"""Per-object shards of a dataset build: what one finished object leaves in ``DIR/shards/``.

A shard holds the object (centred mesh, labelled surface points), its kept
grasps and its filter counts, plus the build key it was made under. Shards
are written atomically, so an interrupted build leaves only whole shards
and a rerun with the same key skips them.
"""
from __future__ import annotations

import hashlib
import json
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from t2g_core.data.grasps.filters import STAGES
from t2g_core.domain.npz_io import load_npz, save_npz

COUNT_FIELDS = ("candidates",) + STAGES + ("simulated",)


def build_key(config: dict) -> str:
    """A short hash of everything that determines a shard's content (preset, seed, hand, version)."""
    return hashlib.sha256(json.dumps(config, sort_keys=True).encode()).hexdigest()[:16]


@dataclass
class Shard:
    """One object's share of the dataset.

    obj_id, category, split: identity; family: its design within the category ('' unknown).
    part_names: the object's parts.
    points/normals (P, 3) float32, labels (P,) int8: surface samples (object frame, m).
    vertices (V, 3) float64, faces (F, 3) int64, face_labels (F,) int64: the centred mesh.
    vec (G, 66) float32, part/intended (G,) int8, types (G,) str, joints (G, 21, 3) float32,
    pd_cm/sd_cm (G,) float64, palmar (G,) float64 palmar share of the contact: kept grasps.
    counts (num parts, len(COUNT_FIELDS)) int64. mass_kg: the object's mass in the filter's
    simulation. seconds / cpu_seconds: wall and CPU time it took; key: the build key.
    """

    obj_id: str
    category: str
    split: str
    family: str
    part_names: tuple[str, ...]
    points: np.ndarray
    normals: np.ndarray
    labels: np.ndarray
    vertices: np.ndarray
    faces: np.ndarray
    face_labels: np.ndarray
    vec: np.ndarray
    part: np.ndarray
    intended: np.ndarray
    types: np.ndarray
    joints: np.ndarray
    pd_cm: np.ndarray
    sd_cm: np.ndarray
    palmar: np.ndarray
    counts: np.ndarray
    mass_kg: float
    seconds: float
    cpu_seconds: float
    key: str


_SCALARS = ("obj_id", "category", "split", "family", "key")
_FLOATS = ("mass_kg", "seconds", "cpu_seconds")


def shard_path(out_dir: Path, obj_id: str) -> Path:
    return Path(out_dir) / "shards" / f"{obj_id}.npz"


def save_shard(out_dir: Path, shard: Shard) -> Path:
    """Write ``shard`` atomically to ``out_dir/shards/{obj_id}.npz``."""
    arrays = {k: np.asarray(v) for k, v in vars(shard).items()}
    arrays["part_names"] = np.array(shard.part_names, dtype=str)
    path = shard_path(out_dir, shard.obj_id)
    save_npz(path, arrays)
    return path


def load_shard(path: Path) -> Shard:
    """Read a shard written by ``save_shard``."""
    a = load_npz(path)
    fields = {k: a[k] for k in a if k not in _SCALARS + _FLOATS + ("part_names",)}
    fields.update({k: str(a[k]) for k in _SCALARS})
    fields.update({k: float(a[k]) for k in _FLOATS})
    return Shard(part_names=tuple(str(p) for p in a["part_names"]), **fields)


def shard_is_current(path: Path, key: str) -> bool:
    """True when ``path`` is a readable shard made under build key ``key``."""
    if not path.is_file():
        return False
    try:
        with np.load(path, allow_pickle=False) as data:
            return str(data["key"]) == key
    except (OSError, ValueError, KeyError, zipfile.BadZipFile):  # a damaged file: build it again
        return False
