"""A picture of a built dataset: ground-truth grasps per category (rows) and part (columns)."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import torch

from t2g_core.domain.npz_io import load_npz
from t2g_core.domain.schema import SLICES, SPLITS
from t2g_core.errors import InputError


def _pick(candidates: np.ndarray, n: int) -> np.ndarray:
    """Up to n of ``candidates`` spread evenly through the list (so across objects)."""
    if len(candidates) <= n:
        return candidates
    return candidates[np.linspace(0, len(candidates) - 1, n).round().astype(int)]


def render_dataset(data_dir: str | Path, out_path: str | Path, *, split: str = "train", per_part: int = 2,
                   mano_path: str | None = None) -> Path:
    """Write a PNG grid: one row per category, ``per_part`` cells per part, each cell one grasp
    (object coloured by part, hand in skin colour) titled with its part and grasp type."""
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")  # headless rendering; before the renderer loads
    from t2g_core.hand import load_hand
    from t2g_core.viz import palette
    from t2g_core.viz.grid import render_grid
    from t2g_core.viz.scene import Scene

    data_dir = Path(data_dir)
    if split not in SPLITS:
        raise InputError(f"unknown split {split!r}; choose one of {', '.join(SPLITS)}")
    path = data_dir / f"{split}.npz"
    if not path.is_file():
        raise InputError(f"{path} not found; build the dataset first (t2g data build --out {data_dir})")
    if per_part < 1:
        raise InputError(f"--per-part must be at least 1, got {per_part}")
    d = load_npz(path)
    if len(d["g_vec"]) == 0:
        raise InputError(f"split {split!r} of {data_dir} holds no grasps")
    hand = load_hand(str(d["g_hand"][0]), mano_path=mano_path)
    cats = list(dict.fromkeys(d["obj_category"].tolist()))
    g_cat = d["obj_category"][d["g_obj"]]
    chosen: list[list[int | None]] = []
    max_parts = d["obj_part_names"].shape[1]
    for cat in cats:
        row: list[int | None] = []
        for p in range(max_parts):
            idx = _pick(np.flatnonzero((g_cat == cat) & (d["g_part"] == p)), per_part)
            row += list(idx) + [None] * (per_part - len(idx))
        chosen.append(row)
    flat = [i for row in chosen for i in row if i is not None]
    vec = torch.as_tensor(d["g_vec"][flat])
    with torch.no_grad():
        verts = hand(vec[:, SLICES["pose"]], vec[:, SLICES["betas"]], vec[:, SLICES["transl"]]).vertices.numpy()
    hand_of = dict(zip(flat, verts))
    meshes: dict[int, tuple] = {}
    cells = []
    for row in chosen:
        cells_row = []
        for i in row:
            if i is None:
                cells_row.append(None)
                continue
            o = int(d["g_obj"][i])
            if o not in meshes:
                m = load_npz(data_dir / "meshes" / f"{d['obj_ids'][o]}.npz")
                colours = np.array([palette.part_colour(int(label)) for label in m["face_labels"]])
                meshes[o] = (m["vertices"], m["faces"], colours)
            part = d["obj_part_names"][o, int(d["g_part"][i])]
            cells_row.append(Scene([meshes[o], (hand_of[i], hand.faces_np, palette.HAND)],
                                   title=f"{part}: {d['g_type'][i]}"))
        cells.append(cells_row)
    cols = [f"part {p + 1}" + (f" #{k + 1}" if per_part > 1 else "") for p in range(max_parts) for k in range(per_part)]
    return render_grid(cells, out_path, row_labels=cats, col_labels=cols,
                       title=f"{data_dir.name}: {split} ground-truth grasps")
