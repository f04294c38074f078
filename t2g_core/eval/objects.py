"""The objects of a built dataset as the evaluation needs them: mesh, labelled points, ground-truth grasps."""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from t2g_core.data.dataset import SplitData
from t2g_core.domain.npz_io import load_npz
from t2g_core.errors import InputError
from t2g_core.geometry.part_mesh import PartMesh

ENV_DATA = "T2G_DATA"
DEFAULT_DATA = Path("data_cache") / "default"


@dataclass
class EvalObject:
    """One object of a split, in its canonical frame (metres).

    index: position in the split; mesh: the watertight labelled mesh
    (``meshes/{obj_id}.npz``); points (P, 3) and labels (P,): the dataset's
    labelled surface samples (what the contact labeller counts, as when the
    training grasps were labelled); part_names: the object's parts, which
    both label arrays index; gt_vec (G, 66) / gt_part (G,) / gt_hand: its
    ground-truth grasps, their contact part index and hand model.
    """

    index: int
    obj_id: str
    category: str
    mesh: PartMesh
    points: np.ndarray
    labels: np.ndarray
    part_names: tuple[str, ...]
    gt_vec: np.ndarray
    gt_part: np.ndarray
    gt_hand: str


def resolve_data_dir(path: str | os.PathLike | None = None) -> Path:
    """The dataset folder: ``path``, else ``$T2G_DATA``, else ``data_cache/default``; InputError if absent."""
    folder = Path(path or os.environ.get(ENV_DATA) or DEFAULT_DATA)
    if not (folder / "test.npz").is_file():
        raise InputError(f"no built dataset at {folder} (test.npz missing); build one with "
                         f"`t2g data build --preset default --out {folder}` or pass --data DIR")
    return folder


def spread_indices(categories: np.ndarray, limit: int | None) -> np.ndarray:
    """Indices of up to ``limit`` objects taken round-robin over categories (first instances first)."""
    cats = np.asarray(categories).astype(str)
    order = []
    per_cat = [np.flatnonzero(cats == c) for c in dict.fromkeys(cats.tolist())]
    for rank in range(max((len(p) for p in per_cat), default=0)):
        order += [int(p[rank]) for p in per_cat if rank < len(p)]
    return np.asarray(order[:limit] if limit is not None else order, dtype=np.int64)


def load_objects(data_dir: str | os.PathLike, split: str, limit: int | None = None,
                 categories: tuple[str, ...] | None = None) -> list[EvalObject]:
    """Up to ``limit`` objects of ``split`` (see ``spread_indices``), with their meshes and grasps;
    with ``categories``, only those categories' objects."""
    data_dir = Path(data_dir)
    data = SplitData.load(data_dir, split)
    a = data.a
    out = []
    cats = a["obj_category"].astype(str)
    pool = np.flatnonzero(np.isin(cats, categories)) if categories else np.arange(len(cats))
    for o in pool[spread_indices(cats[pool], limit)]:
        obj_id = str(a["obj_ids"][o])
        path = data_dir / "meshes" / f"{obj_id}.npz"
        if not path.is_file():
            raise InputError(f"mesh file {path} missing; rebuild the dataset with `t2g data build`")
        m = load_npz(path)
        names = tuple(str(n) for n in a["obj_part_names"][o] if str(n))
        mesh = PartMesh(np.asarray(m["vertices"], np.float64), np.asarray(m["faces"], np.int64),
                        np.asarray(m["face_labels"], np.int64), names, str(a["obj_category"][o]))
        gids = data.grasps_by_object[o]
        hands = sorted({str(h) for h in a["g_hand"][gids]}) or ["openhand"]
        out.append(EvalObject(
            index=int(o), obj_id=obj_id, category=str(a["obj_category"][o]), mesh=mesh,
            points=np.asarray(a["obj_points"][o], np.float64), labels=np.asarray(a["obj_labels"][o], np.int64),
            part_names=names, gt_vec=np.asarray(a["g_vec"][gids], np.float64),
            gt_part=np.asarray(a["g_part"][gids], np.int64), gt_hand=hands[0],
        ))
    return out
