#!/usr/bin/env python3
"""Training throughput, before and after: ``t2g train`` of an older commit against this tree.

Both run the same command on the same data with the same seed, one after the
other and alternating (old, new, old, new, ...) so that a shared machine's
load falls on both alike. The older commit's ``t2g_core`` is exported with
``git archive`` into a temporary folder and run from there (nothing in the
work tree changes). Prints, per model kind and per run, samples/s over the
epochs (training and validation; ``seconds`` of log.json) and end to end (the
whole command, start-up included) and in the training steps alone (log.json
``step_s``: batch preparation, forward, backward, optimiser; no data loading),
then the per-epoch train and validation
losses of both, which must agree: the data of an epoch is a function of seed,
epoch and item, and the speed-ups keep the arithmetic.

A sample is one grasp (diffusion, vae) or one (cloud, part) item (segnet).

    .venv/bin/python scripts/bench_training.py --data data_cache/tiny --kinds diffusion vae \\
        --epochs 3 --rounds 2 --baseline 9238494 [--train-objects 50] [--threads 2] [--json out.json]
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
TRAIN_CLI = "import sys; from t2g_core.cli import main; sys.exit(main(sys.argv[1:]))"


OLD_GRASPS_PER_CLOUD = 4  # the baseline's only setting (it had no flag for it)


def new_default_grasps_per_cloud() -> int:
    """This tree's default grasps per cloud view (``TrainOptions``)."""
    from t2g_core.training.options import train_defaults

    return train_defaults()["grasps_per_cloud"]


def export_tree(rev: str, dest: Path) -> Path:
    """``t2g_core`` of commit ``rev`` under ``dest`` (via git archive)."""
    dest.mkdir(parents=True, exist_ok=True)
    archive = subprocess.run(["git", "-C", str(REPO), "archive", rev, "t2g_core"], check=True, capture_output=True)
    subprocess.run(["tar", "-x", "-C", str(dest)], input=archive.stdout, check=True)
    return dest


def subset_data(data: Path, dest: Path, train_objects: int) -> Path:
    """A copy of ``data`` whose train split keeps ``train_objects`` objects spread evenly over it
    (with their grasps); the other splits and the manifest are copied as they are."""
    import shutil

    import numpy as np

    from t2g_core.domain.npz_io import load_npz, save_npz

    dest.mkdir(parents=True, exist_ok=True)
    for f in data.iterdir():
        if f.is_file() and f.name != "train.npz":
            shutil.copy2(f, dest / f.name)
    a = load_npz(data / "train.npz")
    n = len(a["obj_ids"])
    keep = np.unique(np.linspace(0, n - 1, min(train_objects, n)).round().astype(int))
    new_index = np.full(n, -1)
    new_index[keep] = np.arange(len(keep))
    rows = np.flatnonzero(new_index[a["g_obj"]] >= 0)
    out = {k: (v[keep] if k.startswith("obj_") else v[rows] if k.startswith("g_") else v) for k, v in a.items()}
    out["g_obj"] = new_index[a["g_obj"][rows]].astype(a["g_obj"].dtype)
    save_npz(dest / "train.npz", out)
    return dest


def samples_per_epoch(data: Path, kind: str, grasps_per_cloud: int) -> int:
    """Grasps (diffusion, vae: every object's grasps topped up to whole groups) or items (segnet) per epoch."""
    import numpy as np

    from t2g_core.data.dataset import PartSegDataset, SplitData, ViewOptions

    split = SplitData.load(data, "train")
    if kind == "segnet":
        return len(PartSegDataset(split, ViewOptions(num_points=16, rotate=False, text_style="template")))
    counts = np.bincount(split.a["g_obj"], minlength=split.num_objects)
    return int(sum(-(-c // grasps_per_cloud) * grasps_per_cloud for c in counts if c))


def run_once(label: str, cwd: Path, kind: str, args: argparse.Namespace, out: Path) -> dict:
    workers = args.new_workers if label == "new" and args.new_workers is not None else args.workers
    per_cloud = (args.new_grasps_per_cloud or new_default_grasps_per_cloud()) if label == "new" else None
    cmd = [sys.executable, "-c", TRAIN_CLI, "train", kind, "--data", str(args.data.resolve()), "--out", str(out),
           "--epochs", str(args.epochs), "--seed", str(args.seed), "--workers", str(workers),
           "--batch-size", str(args.segnet_batch if kind == "segnet" else args.batch_size),
           "--partial-prob", str(args.partial_prob), "--text-style", args.text_style, "--no-progress"]
    if per_cloud is not None and kind != "segnet":
        cmd += ["--grasps-per-cloud", str(per_cloud)]
    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads), MKL_NUM_THREADS=str(args.threads))
    env.pop("PYTHONPATH", None)  # the working directory decides which t2g_core runs
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"{label} {kind} failed ({proc.returncode}):\n{proc.stderr[-3000:]}")
    log = json.loads((out / "log.json").read_text())["epochs"]
    per_cloud = per_cloud or OLD_GRASPS_PER_CLOUD
    return {"label": label, "kind": kind, "wall_s": wall, "epoch_s": sum(e["seconds"] for e in log),
            "grasps_per_cloud": None if kind == "segnet" else per_cloud,
            "samples": samples_per_epoch(args.data, kind, per_cloud) * args.epochs,
            "step_s": sum(e["steps"] * e["step_s"] for e in log),
            "train_loss": [e["train_loss"] for e in log], "val_loss": [e.get("val_loss") for e in log]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", type=Path, default=REPO / "data_cache" / "tiny")
    ap.add_argument("--segnet-data", type=Path, default=None, help="dataset for segnet (default: --data)")
    ap.add_argument("--kinds", nargs="+", default=["diffusion", "vae", "segnet"])
    ap.add_argument("--baseline", default="9238494", help="commit to compare with (the last one before the speed-ups)")
    ap.add_argument("--epochs", type=int, default=3)
    ap.add_argument("--rounds", type=int, default=2, help="old/new pairs per kind, alternating")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--batch-size", type=int, default=64)
    ap.add_argument("--segnet-batch", type=int, default=16)
    ap.add_argument("--workers", type=int, default=0, help="DataLoader workers of both")
    ap.add_argument("--new-workers", type=int, default=None, help="DataLoader workers of the new run (default --workers)")
    ap.add_argument("--new-grasps-per-cloud", type=int, default=None,
                    help="grasps per cloud view of the new run (default: this tree's TrainOptions; the old run: 4)")
    ap.add_argument("--threads", type=int, default=1, help="torch threads of both (OMP_NUM_THREADS)")
    ap.add_argument("--partial-prob", type=float, default=0.25)
    ap.add_argument("--text-style", default="mixed")
    ap.add_argument("--train-objects", type=int, default=None,
                    help="train on this many of the data's train objects (spread evenly), e.g. 50 of the default build")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()

    rows = []
    with tempfile.TemporaryDirectory(prefix="bench_training_") as tmp:
        old_tree = export_tree(args.baseline, Path(tmp) / "old")
        if args.train_objects:
            args.data = subset_data(args.data.resolve(), Path(tmp) / "data", args.train_objects)
        for kind in args.kinds:
            data = args.segnet_data if kind == "segnet" and args.segnet_data else args.data
            run_args = argparse.Namespace(**{**vars(args), "data": data})
            for r in range(args.rounds):
                for label, cwd in (("old", old_tree), ("new", REPO)):
                    row = run_once(label, cwd, kind, run_args, Path(tmp) / f"{kind}_{label}_{r}")
                    n = row["samples"]
                    row.update(round=r, samples=n, samples_per_s=n / row["epoch_s"], end_to_end_per_s=n / row["wall_s"],
                               step_samples_per_s=n / row["step_s"])
                    rows.append(row)
                    print(f"{kind:9s} round {r} {label}: {row['samples_per_s']:7.1f} samples/s over the epochs, "
                          f"{row['step_samples_per_s']:7.1f} in the training steps, "
                          f"{row['end_to_end_per_s']:7.1f} end to end ({n} samples, {row['wall_s']:.1f} s)", flush=True)
    print()
    for kind in args.kinds:
        mine = [r for r in rows if r["kind"] == kind]
        for key, what in (("samples_per_s", "over the epochs"), ("step_samples_per_s", "in the training steps"),
                          ("end_to_end_per_s", "end to end")):
            old = max(r[key] for r in mine if r["label"] == "old")
            new = max(r[key] for r in mine if r["label"] == "new")
            print(f"{kind} {what}: old {old:.1f} / new {new:.1f} samples/s (best of {args.rounds}): {new / old:.2f}x")
        o = next(r for r in mine if r["label"] == "old")
        w = next(r for r in mine if r["label"] == "new")
        for e in range(args.epochs):
            vo, vn = o["val_loss"][e], w["val_loss"][e]
            val = "" if vo is None else f"   val {vo:.6f} / {vn:.6f}"
            print(f"  epoch {e + 1}: train loss old {o['train_loss'][e]:.6f} / new {w['train_loss'][e]:.6f}{val}")
    if args.json:
        args.json.write_text(json.dumps({"args": {k: str(v) for k, v in vars(args).items()}, "runs": rows}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
