"""Core-seconds per kept ground-truth grasp, this tree against other trees, on the same objects.

The objects are generated once here (this tree's generators) and every tree's
``synthesise_object`` runs on exactly those meshes, surface samples and seeds,
with the same budgets, one process per tree, all at the same time (one core
each, torch on one thread), so a shared machine slows them alike. Another
tree is a checkout of an earlier commit, for example::

    git worktree add /tmp/before 6e490c6
    .venv/bin/python scripts/bench_synthesis.py --tree /tmp/before --preset default --objects 6

Prints one table row per tree (objects, candidates, kept, core-s, core-s per
kept grasp, median PD / SD) and the speed-up of this tree over each other one;
``--json FILE`` writes them too.
"""
from __future__ import annotations

import argparse
import inspect
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

# Run in a child: put the given tree first on the path, ahead of the editable install's finder.
_CHILD = """
import sys
sys.meta_path[:] = [f for f in sys.meta_path if "editable" not in type(f).__module__.lower()
                    and "editable" not in getattr(f, "__module__", "").lower()]
sys.path.insert(0, sys.argv[1])
sys.argv = sys.argv[2:]
import runpy
runpy.run_path(sys.argv[0], run_name="__worker__")
"""


def _objects(preset_name: str, count: int, seed: int, out: Path) -> tuple[list[Path], dict]:
    from t2g_core.data.plan import centred_object, job_rng, plan_jobs
    from t2g_core.data.presets import get_preset

    preset = get_preset(preset_name)
    jobs = [j for j in plan_jobs(preset) if j.split == "train"]
    # Round-robin over categories, so a few objects still cover them all.
    by_cat: dict[str, list] = {}
    for j in jobs:
        by_cat.setdefault(j.category, []).append(j)
    order = [j for row in zip(*by_cat.values()) for j in row] if by_cat else []
    files = []
    for job in order[:count]:
        rng = job_rng(seed, job)
        mesh, points, normals, labels = centred_object(job, rng)
        path = out / f"{job.obj_id}.npz"
        np.savez(path, vertices=mesh.vertices, faces=mesh.faces, face_labels=mesh.face_labels,
                 part_names=np.array(mesh.part_names), category=mesh.category, points=points,
                 normals=normals, labels=labels, seed=int(rng.integers(2**31)))
        files.append(path)
    budget = {"grasps_per_part": preset.grasps_per_part, "candidates_per_part": preset.candidates_per_part,
              "max_rounds": preset.max_rounds, "iterations": preset.iterations}
    return files, budget


def _worker(args: argparse.Namespace) -> None:
    """Synthesise on every object file with the tree first on sys.path; print one JSON line."""
    import torch

    torch.set_num_threads(1)
    from t2g_core.data.grasps import synthesise as synth
    from t2g_core.data.grasps.scene import hand_kit
    from t2g_core.geometry.part_mesh import PartMesh
    from t2g_core.hand import load_hand

    budget = json.loads(args.budget)
    config_type = type(inspect.signature(synth.synthesise_object).parameters["config"].default)
    import t2g_core
    print(f"  {args.tree}: t2g_core from {Path(t2g_core.__file__).parent}", file=sys.stderr)
    kit = hand_kit(load_hand("openhand"))
    rows = []
    for f in args.files:
        z = np.load(f)
        mesh = PartMesh(z["vertices"], z["faces"], z["face_labels"], tuple(str(n) for n in z["part_names"]),
                        str(z["category"]))
        cpu = time.process_time()
        got = synth.synthesise_object(
            kit, mesh, z["points"], z["normals"], z["labels"], np.random.default_rng(int(z["seed"])),
            grasps_per_part=budget["grasps_per_part"], candidates_per_part=budget["candidates_per_part"],
            max_rounds=budget["max_rounds"], config=config_type(iterations=budget["iterations"]))
        cpu = time.process_time() - cpu
        cands = int(sum(c["candidates"] for c in got.counts.values()))
        rows.append({"object": Path(f).stem, "cpu_s": cpu, "kept": len(got.vec), "candidates": cands,
                     "pd_cm": got.pd_cm.tolist(), "sd_cm": got.sd_cm.tolist()})
        print(f"  {Path(args.tree).name or args.tree}: {Path(f).stem} kept {len(got.vec)} of {cands} "
              f"in {cpu:.1f} core-s", file=sys.stderr, flush=True)
    print(json.dumps(rows))


def _summary(rows: list[dict]) -> dict:
    cpu = sum(r["cpu_s"] for r in rows)
    kept = sum(r["kept"] for r in rows)
    pd = [x for r in rows for x in r["pd_cm"]]
    sd = [x for r in rows for x in r["sd_cm"]]  # NaN medians when nothing was kept
    return {"objects": len(rows), "candidates": sum(r["candidates"] for r in rows), "kept": kept,
            "core_s": cpu, "core_s_per_kept": cpu / kept if kept else float("inf"),
            "pd_cm_median": float(np.median(pd)) if pd else float("nan"),
            "sd_cm_median": float(np.median(sd)) if sd else float("nan")}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--tree", action="append", default=[], help="another tree to compare (repeatable)")
    p.add_argument("--preset", default="default", help="the build preset whose jobs and budgets to use")
    p.add_argument("--objects", type=int, default=6, help="how many train objects (round-robin over categories)")
    p.add_argument("--iterations", type=int, help="optimiser steps (default: the preset's)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", type=Path, help="also write the summary here")
    p.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--budget", help=argparse.SUPPRESS)
    p.add_argument("files", nargs="*", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.worker:
        args.tree = args.tree[0]
        _worker(args)
        return 0
    trees = [ROOT] + [Path(t).resolve() for t in args.tree]
    with tempfile.TemporaryDirectory() as tmp:
        files, budget = _objects(args.preset, args.objects, args.seed, Path(tmp))
        if args.iterations:
            budget["iterations"] = args.iterations
        print(f"{len(files)} objects ({', '.join(f.stem for f in files)}), budgets {budget}", file=sys.stderr)
        env = {**os.environ, "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
        procs = []
        for tree in trees:
            cmd = [sys.executable, "-c", _CHILD, str(tree), str(Path(__file__).resolve()), "--worker",
                   "--tree", str(tree), "--budget", json.dumps(budget), *map(str, files)]
            procs.append(subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True, env=env, cwd=tree))
        outs = [proc.communicate()[0] for proc in procs]
        if any(proc.returncode for proc in procs):
            print("a tree's worker failed (its error is above)", file=sys.stderr)
            return 1
    results = {str(t): _summary(json.loads(o.strip().splitlines()[-1])) for t, o in zip(trees, outs)}
    print(f"{'tree':40s} {'objects':>7s} {'cands':>6s} {'kept':>5s} {'core-s':>8s} {'core-s/kept':>11s} "
          f"{'PD cm':>6s} {'SD cm':>6s}")
    for tree, s in results.items():
        print(f"{tree[-40:]:40s} {s['objects']:7d} {s['candidates']:6d} {s['kept']:5d} {s['core_s']:8.1f} "
              f"{s['core_s_per_kept']:11.3f} {s['pd_cm_median']:6.3f} "
              f"{s['sd_cm_median']:6.3f}")
    mine = results[str(ROOT)]["core_s_per_kept"]
    for tree in trees[1:]:
        print(f"speed-up of this tree over {tree}: {results[str(tree)]['core_s_per_kept'] / mine:.2f}x per kept grasp")
    if args.json:
        args.json.write_text(json.dumps({"budget": budget, "trees": results}, indent=1))
    return 0


if __name__ in ("__main__", "__worker__"):
    sys.exit(main())
