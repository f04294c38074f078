"""Write a contact sheet of the procedural objects: one row per category, one column per instance.

Faces are coloured by part (``t2g_core.viz.palette``); each row label lists the
category's parts in colour order. Usage:

    .venv/bin/python scripts/render_objects.py --out docs/objects.png [--per-row 6] [--split train]
"""
from __future__ import annotations

import argparse
from pathlib import Path

from tqdm import tqdm

from t2g_core.data.objects import generate_object, list_categories
from t2g_core.domain.splits import instance_seeds, splits_for
from t2g_core.viz import palette
from t2g_core.viz.grid import render_grid
from t2g_core.viz.scene import Scene

COLOUR_NAMES = ("orange", "sky", "green", "yellow", "blue", "vermillion")  # palette.PART_COLOURS order


def main(argv: list[str] | None = None) -> Path:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("objects.png"), help="PNG to write")
    ap.add_argument("--per-row", type=int, default=6, help="instances per category")
    ap.add_argument("--split", default="train", help="seen categories' split (unseen ones use 'unseen')")
    ap.add_argument("--view", default="iso", help="camera view name (t2g_core.viz.camera)")
    ap.add_argument("--cell", type=int, default=220, help="cell size in pixels")
    args = ap.parse_args(argv)

    rows, labels = [], []
    for category in tqdm(list_categories(), desc="objects"):
        split = args.split if args.split in splits_for(category) else "unseen"
        meshes = [generate_object(category, s) for s in instance_seeds(category, split, args.per_row)]
        rows.append([Scene(meshes=[(m.vertices, m.faces, palette.part_colours(m.face_labels))]) for m in meshes])
        parts = meshes[0].part_names
        labels.append(f"{category} ({', '.join(f'{p}={COLOUR_NAMES[i]}' for i, p in enumerate(parts))})")
    out = render_grid(rows, args.out, row_labels=labels, cell_size=(args.cell, args.cell), view=args.view,
                      title="Procedural part-labelled objects (one row per category)")
    print(out)
    return out


if __name__ == "__main__":
    main()
