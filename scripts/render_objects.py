"""Write a contact sheet of the procedural objects: one row per category, one column per family.

Faces are coloured by part (``t2g_core.viz.palette``); each row label lists the
category's parts in colour order, each cell names its family and its largest
size. Every cell is one instance of the category's split (the first of its
split's instance seeds whose family it is, rebuilt as that family otherwise).
Usage:

    .venv/bin/python scripts/render_objects.py --out docs/objects.png [--split train] [--view 0.6,-1,0.7] \\
        [--per-family 1] [--categories mug,bottle]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from tqdm import tqdm

from t2g_core.data.objects import generate_object, list_categories, object_family, object_spec
from t2g_core.domain.splits import instance_seeds, splits_for
from t2g_core.viz import palette
from t2g_core.viz.grid import render_grid
from t2g_core.viz.scene import Scene

COLOUR_NAMES = ("orange", "sky", "green", "yellow", "blue", "vermillion")  # palette.PART_COLOURS order


def family_seeds(category: str, split: str, per_family: int = 1, pool: int = 256) -> list[tuple[str, int]]:
    """(family, seed) cells: per family the first ``per_family`` of ``pool`` instance seeds of ``split``
    that draw it (topped up with the first seeds, rebuilt as that family)."""
    seeds = instance_seeds(category, split, pool)
    cells = []
    for family in object_spec(category).families:
        own = [s for s in seeds if object_family(category, s) == family][:per_family]
        cells += [(family, s) for s in own + seeds[: per_family - len(own)]]
    return cells


def main(argv: list[str] | None = None) -> Path:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("objects.png"), help="PNG to write")
    ap.add_argument("--split", default="train", help="seen categories' split (unseen ones use 'unseen')")
    ap.add_argument("--view", default="0.6,-1,0.7",
                    help="camera view: a name (t2g_core.viz.camera) or a direction x,y,z towards the camera")
    ap.add_argument("--cell", type=int, default=220, help="cell size in pixels")
    ap.add_argument("--per-family", type=int, default=1, help="instances per family")
    ap.add_argument("--categories", default=None, help="comma-separated category keys (default: all)")
    args = ap.parse_args(argv)
    view = [float(v) for v in args.view.split(",")] if "," in args.view else args.view

    rows, labels = [], []
    categories = args.categories.split(",") if args.categories else list_categories()
    for category in tqdm(categories, desc="objects"):
        split = args.split if args.split in splits_for(category) else "unseen"
        row = []
        for family, seed in family_seeds(category, split, args.per_family):
            m = generate_object(category, seed, family)
            size_cm = 100 * np.ptp(m.vertices, axis=0).max()
            row.append(Scene(meshes=[(m.vertices, m.faces, palette.part_colours(m.face_labels))],
                             title=f"{family} {size_cm:.0f} cm"))
        rows.append(row)
        parts = m.part_names
        labels.append(f"{category} ({', '.join(f'{p}={COLOUR_NAMES[i]}' for i, p in enumerate(parts))})")
    out = render_grid(rows, args.out, row_labels=labels, cell_size=(args.cell, args.cell), view=view,
                      title="Procedural part-labelled objects: one row per category, one column per family")
    print(out)
    return out


if __name__ == "__main__":
    main()
