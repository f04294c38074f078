"""Grasp banks: a built dataset's grasps in one compact file, from which ``t2g data build`` restores it.

A bank keeps what synthesis costs hours to make and nothing that is cheap
to remake: per object its identity (category, split, index, generator seed,
family), its filter counts, mass and build times; per grasp its 66-d vector,
part labels, type and quality (PD, SD, palmar share). The objects, their
surface samples and the hands' joints are rebuilt from the seeds, so a bank
of the default build fits in a few MB. A bank is valid for the code that
made it: it records the build key (preset, seed, hand and ``code_digest``),
and restoring checks it. A partial bank (an interrupted build) restores what
it holds; the build then makes the rest.

File: byte-reproducible ``.npz`` (``t2g_core.domain.npz_io``), no pickles.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import torch

from t2g_core.data.object_shard import dataset_build_key
from t2g_core.data.plan import ObjectJob, centred_object, job_rng, plan_jobs
from t2g_core.data.presets import BuildPreset
from t2g_core.data.shards import COUNT_FIELDS, Shard, load_shard, save_shard, shard_is_current, shard_path
from t2g_core.domain.npz_io import load_npz, save_npz
from t2g_core.domain.schema import SLICES
from t2g_core.errors import InputError

BANK_FORMAT = 1
BANKS_DIR = Path(__file__).resolve().parents[1] / "assets" / "banks"


def shipped_bank(preset: str) -> Path | None:
    """The bank shipped for ``preset`` (``t2g_core/assets/banks/{preset}.npz``), or None."""
    path = BANKS_DIR / f"{preset}.npz"
    return path if path.is_file() else None


def export_bank(data_dir: str | Path, out: str | Path, preset: BuildPreset | None = None, seed: int = 0,
                hand: str = "openhand") -> dict:
    """Write the bank of the shards in ``data_dir`` to ``out``; returns its summary.

    All shards must share one build key (one build); a partial build is fine.
    The build's preset, seed and hand come from its manifest; a build still
    running or interrupted has none yet, so name them (``preset``, ``seed``,
    ``hand``), and the shards' key must be theirs.
    """
    paths = sorted((Path(data_dir) / "shards").glob("*.npz"))
    if not paths:
        raise InputError(f"no shards in {Path(data_dir) / 'shards'}: build the dataset first")
    shards = [load_shard(p) for p in paths]
    keys = {s.key for s in shards}
    if len(keys) != 1:
        raise InputError(f"the shards of {data_dir} come from {len(keys)} builds; rebuild it before banking")
    manifest_path = Path(data_dir) / "manifest.json"
    manifest = json.loads(manifest_path.read_text()) if manifest_path.is_file() else {}
    if preset is not None:
        if dataset_build_key(preset, seed, hand) not in keys:
            raise InputError(f"the shards of {data_dir} were not built with preset {preset.name!r}, seed {seed} "
                             f"and hand {hand!r} by this code")
        manifest = {"preset": preset.name, "preset_config": preset.to_json(), "seed": seed, "hand": hand}
    elif "preset_config" not in manifest:
        raise InputError(f"{data_dir} has no manifest.json yet (a build still running or interrupted): "
                         "name its --preset (and --seed, --hand if not the defaults)")
    jobs = {j.obj_id: j for j in plan_jobs(BuildPreset(**manifest["preset_config"]))}
    missing = [s.obj_id for s in shards if s.obj_id not in jobs]
    if missing:
        raise InputError(f"{data_dir}/manifest.json does not plan {missing[:3]}...: run t2g data build there first")
    k = max(len(s.part_names) for s in shards)

    def pad(c: np.ndarray) -> np.ndarray:
        return np.pad(c, ((0, k - len(c)), (0, 0)))

    arrays = {
        "format": np.array(BANK_FORMAT),
        "build_key": np.array(shards[0].key),
        "manifest": np.array(json.dumps({f: manifest.get(f) for f in ("preset", "preset_config", "seed", "hand")})),
        "obj_id": np.array([s.obj_id for s in shards]),
        "obj_instance_seed": np.array([jobs[s.obj_id].instance_seed for s in shards], np.int64),
        "obj_family": np.array([s.family for s in shards]),
        "obj_mass_kg": np.array([s.mass_kg for s in shards]),
        "obj_seconds": np.array([s.seconds for s in shards]),
        "obj_cpu_seconds": np.array([s.cpu_seconds for s in shards]),
        "obj_counts": np.stack([pad(s.counts) for s in shards]).astype(np.int32),
        "obj_num_parts": np.array([len(s.part_names) for s in shards], np.int8),
        "g_obj": np.repeat(np.arange(len(shards)), [len(s.vec) for s in shards]).astype(np.int32),
        "g_vec": np.concatenate([s.vec for s in shards]).astype(np.float32),
        "g_part": np.concatenate([s.part for s in shards]).astype(np.int8),
        "g_intended": np.concatenate([s.intended for s in shards]).astype(np.int8),
        "g_type": np.concatenate([s.types for s in shards]).astype(str),
        "g_pd_cm": np.concatenate([s.pd_cm for s in shards]),
        "g_sd_cm": np.concatenate([s.sd_cm for s in shards]),
        "g_palmar": np.concatenate([s.palmar for s in shards]),
    }
    save_npz(out, arrays)
    return {"bank": str(out), "objects": len(shards), "grasps": int(len(arrays["g_vec"])),
            "bytes": Path(out).stat().st_size, "build_key": shards[0].key}


def restore_bank(bank: str | Path, out_dir: str | Path, jobs: list[ObjectJob], seed: int, key: str, hand) -> int:
    """Write the shards of ``jobs`` that ``bank`` holds into ``out_dir``; returns how many.

    ``key`` is the build key of the build being made; a bank made under
    another key (other code, preset, seed or hand) raises InputError. Shards
    already current are left alone. ``hand``: the loaded hand model (joints
    are recomputed from the grasp vectors).
    """
    a = load_npz(bank)
    if int(a["format"]) != BANK_FORMAT:
        raise InputError(f"{bank} is a format-{int(a['format'])} bank; this version reads format {BANK_FORMAT}")
    if str(a["build_key"]) != key:
        raise InputError(f"the grasp bank {bank} was made by other code or settings (build key "
                         f"{a['build_key']}, this build {key}); build with --from-scratch, or use the "
                         "version of text2grasp_ros that made it")
    row = {str(o): i for i, o in enumerate(a["obj_id"])}
    restored = 0
    for job in jobs:
        i = row.get(job.obj_id)
        path = shard_path(Path(out_dir), job.obj_id)
        if i is None or shard_is_current(path, key):
            continue
        if int(a["obj_instance_seed"][i]) != job.instance_seed:
            raise InputError(f"bank object {job.obj_id} has another generator seed than this build plans")
        mesh, points, normals, labels = centred_object(job, job_rng(seed, job))
        g = a["g_obj"] == i
        vec = a["g_vec"][g]
        v = torch.as_tensor(vec)
        with torch.no_grad():
            joints = hand(v[:, SLICES["pose"]], v[:, SLICES["betas"]], v[:, SLICES["transl"]]).joints.numpy()
        save_shard(Path(out_dir), Shard(
            obj_id=job.obj_id, category=job.category, split=job.split, family=str(a["obj_family"][i]),
            part_names=tuple(mesh.part_names), points=points.astype(np.float32), normals=normals.astype(np.float32),
            labels=labels.astype(np.int8), vertices=np.asarray(mesh.vertices, np.float64),
            faces=np.asarray(mesh.faces, np.int64), face_labels=np.asarray(mesh.face_labels, np.int64), vec=vec,
            part=a["g_part"][g], intended=a["g_intended"][g], types=a["g_type"][g], joints=joints.astype(np.float32),
            pd_cm=a["g_pd_cm"][g], sd_cm=a["g_sd_cm"][g], palmar=a["g_palmar"][g],
            counts=a["obj_counts"][i][: int(a["obj_num_parts"][i])].astype(np.int64)[:, : len(COUNT_FIELDS)],
            mass_kg=float(a["obj_mass_kg"][i]), seconds=float(a["obj_seconds"][i]),
            cpu_seconds=float(a["obj_cpu_seconds"][i]), key=key,
        ))
        restored += 1
    return restored
