"""One object's shard and the build key it is made under.

``build_object`` turns one planned job (``t2g_core.data.plan``) into its
shard: the object rebuilt from its seed, its ground-truth grasps from
``t2g_core.data.grasps``. ``dataset_build_key`` names what the shard's
content depends on: the preset, seed and hand, and a digest of the code that
makes shards (``t2g_core.data.code_digest``). The code that runs jobs
(``t2g_core.data.build``'s worker processes, ``t2g_core.data.ray_executor``)
is not part of it, so changing how a build runs keeps built shards and
shipped grasp banks current.
"""
from __future__ import annotations

import time

import numpy as np

from t2g_core.data.code_digest import code_digest
from t2g_core.data.grasps.optimise import SearchConfig
from t2g_core.data.grasps.scene import HandKit
from t2g_core.data.grasps.synthesise import synthesise_object
from t2g_core.data.plan import ObjectJob, centred_object, job_rng
from t2g_core.data.presets import BuildPreset
from t2g_core.data.shards import COUNT_FIELDS, Shard, build_key


def build_object(kit: HandKit, job: ObjectJob, preset: BuildPreset, seed: int, key: str) -> Shard:
    """Synthesise one object's shard (no file written)."""
    start, cpu = time.perf_counter(), time.process_time()
    rng = job_rng(seed, job)
    mesh, points, normals, labels = centred_object(job, rng)
    grasps = synthesise_object(
        kit, mesh, points, normals, labels, rng,
        grasps_per_part=preset.grasps_per_part, candidates_per_part=preset.candidates_per_part,
        max_rounds=preset.max_rounds, config=SearchConfig(iterations=preset.iterations),
    )
    counts = np.array([[grasps.counts[p][f] for f in COUNT_FIELDS] for p in range(len(mesh.part_names))])
    return Shard(
        obj_id=job.obj_id, category=job.category, split=job.split, family=mesh.family or "",
        part_names=tuple(mesh.part_names),
        points=points.astype(np.float32), normals=normals.astype(np.float32), labels=labels.astype(np.int8),
        vertices=np.asarray(mesh.vertices, np.float64), faces=np.asarray(mesh.faces, np.int64),
        face_labels=np.asarray(mesh.face_labels, np.int64), vec=grasps.vec, part=grasps.part,
        intended=grasps.intended, types=grasps.types, joints=grasps.joints, pd_cm=grasps.pd_cm,
        sd_cm=grasps.sd_cm, palmar=grasps.palmar, counts=counts, mass_kg=grasps.mass_kg,
        seconds=time.perf_counter() - start,
        cpu_seconds=time.process_time() - cpu, key=key,
    )


def dataset_build_key(preset: BuildPreset, seed: int, hand: str) -> str:
    """The build key of shards (and grasp banks) that this code makes for (preset, seed, hand)."""
    return build_key({"preset": preset.to_json(), "seed": seed, "hand": hand, "code": code_digest()})
