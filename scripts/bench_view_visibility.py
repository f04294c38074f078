"""How much of what a camera truly sees do single-view partial clouds keep, on thin parts and overall?

Truth: a surface point is visible from a viewpoint when the ray to it meets
the mesh first within 1 mm of it (trimesh ray casting on the procedural mesh).
Views: ``views.hidden_point_removal`` at several radius exponents, on 4,096
surface points, from random viewpoints 0.4-1 m away. Prints recall (share of
the truly visible points kept) and precision (share of kept points truly
visible) per exponent, on the thin parts and on all points. Usage:

    .venv/bin/python scripts/bench_view_visibility.py [--views 6] [--exponents 1.5,2.0,2.2,2.5]
"""
from __future__ import annotations

import argparse

import numpy as np

from t2g_core.data.objects import generate_object
from t2g_core.geometry import views
from t2g_core.geometry.sampling import sample_surface

THIN = (("wine_glass", "stem"), ("mug", "handle"), ("bottle", "neck"), ("knife", "blade"), ("scissors", "handles"))


def truly_visible(mesh, points: np.ndarray, viewpoint: np.ndarray) -> np.ndarray:
    """(N,) bool: the first hit of the ray from ``viewpoint`` towards each point lies within 1 mm of it."""
    tm = mesh.to_trimesh()
    d = points - viewpoint
    dist = np.linalg.norm(d, axis=1)
    hits, ray, _ = tm.ray.intersects_location(np.repeat(viewpoint[None], len(d), 0), d / dist[:, None],
                                              multiple_hits=False)
    first = np.full(len(d), np.inf)
    first[ray] = np.linalg.norm(hits - viewpoint, axis=1)
    return first > dist - 1e-3


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--views", type=int, default=6, help="random viewpoints per object")
    ap.add_argument("--exponents", default="1.5,2.0,2.2,2.5", help="hidden point removal radius exponents")
    ap.add_argument("--seed", type=int, default=1, help="instance seed of every object")
    args = ap.parse_args(argv)
    exponents = [float(e) for e in args.exponents.split(",")]
    counts = {e: np.zeros(6) for e in exponents}  # thin: truth, kept, both; all: truth, kept, both
    rng = np.random.default_rng(0)
    for category, part in THIN:
        mesh = generate_object(category, args.seed)
        cloud = sample_surface(mesh, 4096, seed=0)
        thin = cloud.labels == mesh.part_names.index(part)
        for _ in range(args.views):
            viewpoint = views.random_viewpoint(cloud.points, rng)
            truth = truly_visible(mesh, cloud.points, viewpoint)
            for e in exponents:
                kept = np.zeros(len(truth), dtype=bool)
                kept[views.hidden_point_removal(cloud.points, viewpoint, e)] = True
                counts[e] += [(truth & thin).sum(), (kept & thin).sum(), (kept & truth & thin).sum(),
                              truth.sum(), kept.sum(), (kept & truth).sum()]
    out = {}
    for e, c in counts.items():
        out[e] = {"thin_recall": c[2] / c[0], "thin_precision": c[2] / c[1], "recall": c[5] / c[3],
                  "precision": c[5] / c[4]}
        print(f"exponent {e:.1f}: thin parts recall {out[e]['thin_recall']:.2f} precision "
              f"{out[e]['thin_precision']:.2f} | all points recall {out[e]['recall']:.2f} "
              f"precision {out[e]['precision']:.2f}")
    return out


if __name__ == "__main__":
    main()
