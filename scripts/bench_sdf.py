"""Benchmark the signed distance grid build (``SDFGrid.from_mesh``) on a 10,000-face mesh.

Builds the grid of a 2,500-section cylinder (10,000 faces) at each
resolution ``--repeats`` times and prints the median seconds (the target
is well under 2 s at resolution 64 on two CPU cores); ``--json PATH``
writes the numbers (``-`` for stdout).

usage: python scripts/bench_sdf.py [--resolutions 32 64] [--repeats N] [--json PATH]
"""
from __future__ import annotations

import argparse
import platform
import statistics
import time

import torch
import trimesh

from t2g_core.cli.output import write_json
from t2g_core.geometry.sdf import SDFGrid


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolutions", type=int, nargs="+", default=[32, 64])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    mesh = trimesh.creation.cylinder(radius=0.04, height=0.12, sections=2500)
    out = {"faces": len(mesh.faces), "torch_threads": torch.get_num_threads(), "machine": platform.processor(),
           "median_s": {}}
    for res in args.resolutions:
        times = []
        for _ in range(args.repeats):
            start = time.perf_counter()
            SDFGrid.from_mesh(mesh, resolution=res)
            times.append(time.perf_counter() - start)
        out["median_s"][str(res)] = statistics.median(times)
        print(f"SDFGrid.from_mesh, {len(mesh.faces)} faces, resolution {res}: {statistics.median(times):.3f} s "
              f"(median of {args.repeats})")
    write_json(out, args.json)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
