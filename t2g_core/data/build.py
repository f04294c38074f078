"""``t2g data build``: procedural objects + synthesised ground-truth grasps -> a dataset folder.

Plan: every (category, split, instance) of the preset is one job
(``t2g_core.data.plan``), whose object gets its grasps from
``t2g_core.data.grasps``. Jobs run in ``workers`` processes (one torch
thread each; ``workers <= 1`` runs them here) or as Ray tasks. Each finished
object is saved as a shard (``t2g_core.data.shards``); a rerun skips shards
made under the same build key (preset, seed, hand and a digest of the code
that makes shards), and a grasp bank made under that key restores its
shards without synthesis (``t2g_core.data.bank``). When every shard exists
the split files, meshes and manifest are assembled (layout:
``t2g_core.domain.schema``).
"""
from __future__ import annotations

import contextlib
import json
import multiprocessing
import signal
import threading
import time
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from t2g_core.data import manifest as manifest_mod
from t2g_core.data.grasps.scene import HandKit, hand_kit
from t2g_core.data.object_shard import build_object, dataset_build_key
from t2g_core.domain.atomic_file import atomic_path
from t2g_core.domain.npz_io import save_npz, sha256_files
from t2g_core.data.plan import ObjectJob, plan_jobs
from t2g_core.data.presets import BuildPreset
from t2g_core.domain.schema import GRASP_DIM, NUM_SURFACE_POINTS, SPLITS
from t2g_core.data.shards import Shard, load_shard, save_shard, shard_is_current, shard_path
from t2g_core.errors import InputError
from t2g_core.hand import load_hand


# ----------------------------------------------------------------------------- workers

_KIT: HandKit | None = None
# A worker process is replaced after this many objects: its memory grows with every object it
# builds (NOTES.md, Risks), and a fresh one starts from the hand kit alone.
OBJECTS_PER_WORKER = 25


def _init_worker(hand: str, mano_path: str | None) -> None:
    global _KIT
    torch.set_num_threads(1)
    _KIT = hand_kit(load_hand(hand, mano_path=mano_path))


def _run_job(job: ObjectJob, preset: BuildPreset, seed: int, out_dir: str, key: str) -> tuple[str, int, float]:
    shard = build_object(_KIT, job, preset, seed, key)
    save_shard(Path(out_dir), shard)
    return shard.obj_id, len(shard.vec), shard.seconds


def _run_all(todo: list[ObjectJob], preset: BuildPreset, seed: int, out_dir: Path, key: str, hand: str,
             mano_path: str | None, workers: int, bar: tqdm, executor: str = "local",
             address: str | None = None) -> None:
    def done(result: tuple[str, int, float]) -> None:
        bar.update(1)
        bar.set_postfix(last=result[0], grasps=result[1], s=f"{result[2]:.0f}")

    if executor == "ray":
        from t2g_core.data.ray_executor import run_on_ray

        def save(shard: Shard) -> None:
            save_shard(out_dir, shard)
            done((shard.obj_id, len(shard.vec), shard.seconds))

        run_on_ray(todo, preset, seed, key, hand, mano_path, workers, address, save)
        return

    if workers <= 1:
        threads = torch.get_num_threads()
        torch.set_num_threads(1)  # the same arithmetic as in a worker: builds match
        try:
            _init_worker(hand, mano_path)
            for job in todo:
                done(_run_job(job, preset, seed, str(out_dir), key))
        finally:
            torch.set_num_threads(threads)
        return
    ctx = multiprocessing.get_context("spawn")  # no forked torch state
    pool = ctx.Pool(workers, initializer=_init_worker, initargs=(hand, mano_path),
                    maxtasksperchild=OBJECTS_PER_WORKER)
    try:
        for result in pool.imap_unordered(_run_packed, [(job, preset, seed, str(out_dir), key) for job in todo]):
            done(result)
        pool.close()
    except BaseException:  # an interrupt or a failed job: stop the workers now; finished shards stay
        pool.terminate()
        raise
    finally:
        pool.join()


def _run_packed(args: tuple) -> tuple[str, int, float]:
    return _run_job(*args)


@contextlib.contextmanager
def _terminate_as_interrupt():
    """While building, SIGTERM stops the build like Ctrl-C (workers stopped, shards kept)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


# ----------------------------------------------------------------------------- assembly

def _split_arrays(shards: list[Shard], max_parts: int, hand: str) -> dict[str, np.ndarray]:
    """The arrays of one split file (schema.SPLIT_ARRAYS) from its shards, in order."""
    def stack(name: str, shape: tuple, dtype) -> np.ndarray:
        return np.stack([getattr(s, name) for s in shards]).astype(dtype) if shards else np.zeros(shape, dtype)

    def cat(name: str, shape: tuple, dtype) -> np.ndarray:
        return np.concatenate([getattr(s, name) for s in shards]).astype(dtype) if shards else np.zeros(shape, dtype)

    names = [list(s.part_names) + [""] * (max_parts - len(s.part_names)) for s in shards]
    num = [len(s.vec) for s in shards]
    return {
        "obj_ids": np.array([s.obj_id for s in shards], dtype=str),
        "obj_category": np.array([s.category for s in shards], dtype=str),
        "obj_part_names": np.array(names, dtype=str).reshape(len(shards), max_parts),
        "obj_points": stack("points", (0, NUM_SURFACE_POINTS, 3), np.float32),
        "obj_normals": stack("normals", (0, NUM_SURFACE_POINTS, 3), np.float32),
        "obj_labels": stack("labels", (0, NUM_SURFACE_POINTS), np.int8),
        "g_obj": np.repeat(np.arange(len(shards)), num).astype(np.int32),
        "g_vec": cat("vec", (0, GRASP_DIM), np.float32),
        "g_part": cat("part", (0,), np.int8),
        "g_intended_part": cat("intended", (0,), np.int8),
        "g_type": cat("types", (0,), str),
        "g_hand": np.array([hand] * sum(num), dtype=str),
    }


def assemble(out_dir: Path, jobs: list[ObjectJob], hand: str) -> tuple[list[Shard], str]:
    """Write the split files and meshes from the shards of ``jobs``; returns the shards and the hash."""
    shards = [load_shard(shard_path(out_dir, j.obj_id)) for j in jobs]
    max_parts = max((len(s.part_names) for s in shards), default=1)
    files = []
    for split in SPLITS:
        path = out_dir / f"{split}.npz"
        save_npz(path, _split_arrays([s for s in shards if s.split == split], max_parts, hand))
        files.append(path)
    for s in shards:
        save_npz(out_dir / "meshes" / f"{s.obj_id}.npz", {
            "vertices": s.vertices, "faces": s.faces, "face_labels": s.face_labels,
            "part_names": np.array(s.part_names, dtype=str), "category": np.array(s.category),
        })
    return shards, sha256_files(files)


EXECUTORS = ("local", "ray")


def build_dataset(preset: BuildPreset, out_dir: str | Path, *, workers: int = 2, seed: int = 0,
                  hand: str = "openhand", mano_path: str | None = None, progress: bool = True,
                  executor: str = "local", address: str | None = None, bank: str | Path | None = None) -> dict:
    """Build (or finish) the dataset of ``preset`` in ``out_dir``; returns the manifest.

    Resumable: objects whose shard exists under the same build key are not
    built again. Deterministic for a given (preset, seed, hand), whatever the
    executor: ``local`` processes (``workers``), or Ray tasks
    (``t2g_core.data.ray_executor``; ``address`` joins a running cluster).
    bank: a grasp bank (``t2g_core.data.bank``) made under this build's key:
    its objects are restored, not synthesised (InputError if the key differs).
    """
    if workers < 0:
        raise InputError(f"--workers must be >= 0, got {workers}")
    if executor not in EXECUTORS:
        raise InputError(f"unknown executor {executor!r}; choose one of {', '.join(EXECUTORS)}")
    if address and executor != "ray":
        raise InputError("--address names a Ray cluster: use it with --executor ray")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    hand_model = load_hand(hand, mano_path=mano_path)  # fail early on a missing MANO file
    key = dataset_build_key(preset, seed, hand)
    jobs = plan_jobs(preset)
    restored = 0
    if bank is not None:
        from t2g_core.data.bank import restore_bank

        restored = restore_bank(bank, out_dir, jobs, seed, key, hand_model)
    todo = [j for j in jobs if not shard_is_current(shard_path(out_dir, j.obj_id), key)]
    start = time.perf_counter()
    with tqdm(total=len(jobs), initial=len(jobs) - len(todo), desc=f"data build ({preset.name})", unit="obj",
              disable=not progress, dynamic_ncols=True) as bar, _terminate_as_interrupt():
        _run_all(todo, preset, seed, out_dir, key, hand, mano_path, workers, bar, executor, address)
    wall = time.perf_counter() - start
    shards, digest = assemble(out_dir, jobs, hand)
    built = {j.obj_id for j in todo}
    kept_now = int(sum(len(s.vec) for s in shards if s.obj_id in built))
    kept = int(sum(len(s.vec) for s in shards))
    cpu_total = float(sum(s.cpu_seconds for s in shards))
    manifest = {
        "preset": preset.name,
        "preset_config": preset.to_json(),
        "seed": seed,
        "hand": hand,
        "build_key": key,
        "counts": manifest_mod.counts_by_split(shards),
        "quality": manifest_mod.quality(shards, preset.grasps_per_part),
        "versions": manifest_mod.versions(),
        "timing": {
            "wall_time_s": wall,
            "objects_built": len(todo),
            "objects_restored_from_bank": restored,
            "workers": workers,
            "executor": executor,
            "object_seconds_total": float(sum(s.seconds for s in shards)),
            # CPU time does not depend on what else runs on the machine: the fairer rate.
            "object_cpu_seconds_total": float(sum(s.cpu_seconds for s in shards)),
            "grasps_per_s": kept_now / wall if todo and wall > 0 else None,
            "grasps_per_cpu_s": kept / cpu_total if cpu_total > 0 else None,
        },
        "hash": digest,
    }
    with atomic_path(out_dir / "manifest.json") as tmp:
        tmp.write_text(json.dumps(manifest, indent=2) + "\n")
    return manifest
