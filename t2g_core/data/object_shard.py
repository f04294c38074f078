"""One object's shard and the build key it is made under.

``build_object`` turns one planned job (``t2g_core.data.plan``) into its
shard: the object rebuilt from its seed, its ground-truth grasps from
``t2g_core.data.grasps``. ``dataset_build_key`` names what the shard's
content depends on: the preset, seed and hand, and ``code_digest``, a digest
of the code that makes shards (the object generators, the synthesiser, the
plan, this module). The code that runs jobs (``t2g_core.data.build``'s
worker processes, ``t2g_core.data.ray_executor``) is not part of it, so
changing how a build runs keeps built shards and shipped grasp banks current.
"""
from __future__ import annotations

import ast
import hashlib
import io
import time
import tokenize
from pathlib import Path

import numpy as np

from t2g_core.data.grasps.optimise import SearchConfig
from t2g_core.data.grasps.scene import HandKit
from t2g_core.data.grasps.synthesise import synthesise_object
from t2g_core.data.plan import ObjectJob, centred_object, job_rng
from t2g_core.data.presets import BuildPreset
from t2g_core.data.shards import COUNT_FIELDS, Shard, build_key
from t2g_core.domain.npz_io import sha256_files
from t2g_core.hand.openhand import ASSET_PATH as OPENHAND_ASSET


# What a shard's content depends on besides the preset, seed and hand: the object generators,
# the synthesiser and this module. Any change to their code makes old shards stale; how the jobs
# are run (``build``'s processes, ``ray_executor``) does not.
_CODE_PACKAGES = ("t2g_core/data/objects", "t2g_core/data/grasps")
_CODE_FILES = ("t2g_core/data/object_shard.py", "t2g_core/data/plan.py", "t2g_core/domain/splits.py", "t2g_core/domain/schema.py",
               "t2g_core/domain/taxonomy.py")


def _code_tokens(path: Path) -> bytes:
    """The tokens of a Python file without comments, docstrings and layout, so that editing
    those keeps built shards (and a shipped grasp bank) current."""
    src = path.read_text()
    docstrings = set()
    for node in ast.walk(ast.parse(src)):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr) \
                and isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
            docstrings.add((body[0].lineno, body[0].col_offset))
    skip = {tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT, tokenize.ENCODING}
    kept = [f"{t.type}:{t.string}" for t in tokenize.generate_tokens(io.StringIO(src).readline)
            if t.type not in skip and not (t.type == tokenize.STRING and t.start in docstrings)]
    return "\n".join(kept).encode()


def code_digest() -> str:
    """sha256 over the code that determines a shard's content (and the open hand's asset bytes)."""
    root = Path(__file__).resolve().parents[2]
    files = sorted(p for pkg in _CODE_PACKAGES for p in (root / pkg).glob("*.py"))
    files += [root / f for f in _CODE_FILES]
    digest = hashlib.sha256()
    for f in files:
        digest.update(f.relative_to(root).as_posix().encode() + b"\0" + _code_tokens(f) + b"\0")
    digest.update(sha256_files([OPENHAND_ASSET]).encode())
    return digest.hexdigest()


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
