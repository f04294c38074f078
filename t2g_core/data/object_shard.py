"""One object's shard and the build key it is made under.

``build_object`` turns one planned job (``t2g_core.data.plan``) into its
shard: the object rebuilt from its seed, its ground-truth grasps from
``t2g_core.data.grasps``. ``dataset_build_key`` names what the shard's
content depends on: the preset, seed and hand, and ``code_digest``, a digest
of the code that makes shards (every ``t2g_core`` module this one and the
hand loader import, read from the source: the object generators, the
synthesiser, the geometry, the filters' metrics, the hand model). The code
that runs jobs (``t2g_core.data.build``'s worker processes,
``t2g_core.data.ray_executor``) is not part of it, so changing how a build
runs keeps built shards and shipped grasp banks current.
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


# What a shard's content depends on besides the preset (its to_json), seed and hand asset: this
# module and every t2g_core module it imports, directly or not (the object generators, the
# synthesiser, the geometry, the filters' metrics), and the hand loader's (the hand model reaches
# ``build_object`` as an argument, not an import); the generator and synthesiser packages whole,
# whatever imports them. Any change to their code makes old shards stale; how the jobs are run
# (``build``'s processes, ``ray_executor``) does not.
_CLOSURE_ROOTS = ("t2g_core/data/object_shard.py", "t2g_core/hand/load.py")
_CODE_PACKAGES = ("t2g_core/data/objects", "t2g_core/data/grasps")
# Imported, but cannot change what a shard holds: messages, file writing, the preset table (the
# preset itself is in the key).
_CONTENT_FREE = ("t2g_core/errors.py", "t2g_core/domain/atomic_file.py", "t2g_core/domain/npz_io.py",
                 "t2g_core/data/presets.py")
_ROOT = Path(__file__).resolve().parents[2]


def shard_code_files() -> list[Path]:
    """The source files ``code_digest`` hashes, sorted: the import closure within ``t2g_core`` of
    ``_CLOSURE_ROOTS`` (read from the source, imports inside functions included) and
    ``_CODE_PACKAGES``, less ``_CONTENT_FREE``."""
    files = set(_import_closure([_ROOT / f for f in _CLOSURE_ROOTS]))
    files |= {p for pkg in _CODE_PACKAGES for p in (_ROOT / pkg).glob("*.py")}
    return sorted(f for f in files if f.relative_to(_ROOT).as_posix() not in _CONTENT_FREE)


def _import_closure(start: list[Path]) -> set[Path]:
    seen: set[Path] = set()
    todo = list(start)
    while todo:
        path = todo.pop()
        if path not in seen:
            seen.add(path)
            todo += _imported_files(path)
    return seen


def _imported_files(path: Path) -> list[Path]:
    """The t2g_core source files that ``path``'s imports load the imported names from (a name a
    package re-exports resolves to the module defining it, not to the whole package)."""
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out += [f for a in node.names if a.name.startswith("t2g_core.") for f in [_module_file(a.name)] if f]
        elif isinstance(node, ast.ImportFrom) and not node.level and (node.module or "").split(".")[0] == "t2g_core":
            for alias in node.names:
                found = _module_file(f"{node.module}.{alias.name}") or _defining_file(node.module, alias.name)
                if found is not None:
                    out.append(found)
    return out


def _module_file(name: str) -> Path | None:
    """The file of dotted module ``name`` (a package's ``__init__.py``), or None."""
    base = _ROOT.joinpath(*name.split("."))
    for f in (base.with_suffix(".py"), base / "__init__.py"):
        if f.is_file():
            return f
    return None


def _defining_file(module: str, name: str) -> Path | None:
    """The file defining ``name`` imported from ``module``: the module itself, or for a package
    whose ``__init__`` re-exports the name, the module it re-exports it from."""
    f = _module_file(module)
    if f is None or f.name != "__init__.py":
        return f
    for node in ast.parse(f.read_text()).body:
        if isinstance(node, ast.ImportFrom) and not node.level and (node.module or "").startswith("t2g_core"):
            for alias in node.names:
                if (alias.asname or alias.name) == name:
                    return _module_file(f"{node.module}.{alias.name}") or _defining_file(node.module, alias.name)
    return f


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
    """sha256 over the code that determines a shard's content (``shard_code_files``) and the open
    hand's asset bytes."""
    digest = hashlib.sha256()
    for f in shard_code_files():
        digest.update(f.relative_to(_ROOT).as_posix().encode() + b"\0" + _code_tokens(f) + b"\0")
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
