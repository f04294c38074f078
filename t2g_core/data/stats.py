"""``t2g data stats``: what a built dataset holds and how good its grasps are.

Reads the build's shards (``DIR/shards``), which keep per-grasp quality
(penetration depth, simulation displacement at the filter's mass, palmar
share) and build times; the split files keep only the grasps.
"""
from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np

from t2g_core.data.dataset import read_manifest
from t2g_core.data.shards import Shard, load_shard
from t2g_core.errors import InputError


def _median(values: list[np.ndarray]) -> float | None:
    flat = np.concatenate(values) if values else np.zeros(0)
    flat = flat[np.isfinite(flat)]
    return float(np.median(flat)) if len(flat) else None


def _quality(shards: list[Shard], pick) -> dict:
    """Counts and medians of the grasps ``pick(shard)`` (a bool mask per shard) selects."""
    masks = [pick(s) for s in shards]
    return {
        "grasps": int(sum(int(m.sum()) for m in masks)),
        "pd_cm_median": _median([s.pd_cm[m] for s, m in zip(shards, masks)]),
        "sd_cm_median": _median([s.sd_cm[m] for s, m in zip(shards, masks)]),
        "palmar_share_median": _median([s.palmar[m] for s, m in zip(shards, masks)]),
    }


def dataset_stats(data_dir: str | Path, quota: int | None = None) -> dict:
    """Objects, grasps, per-(category, part) counts and quality medians, build core-seconds.

    Per part, ``instances_short`` counts the objects with fewer than
    ``quota`` kept grasps aimed at that part (default: the build's
    ``grasps_per_part``). Raises InputError when DIR holds no shards.
    """
    root = Path(data_dir)
    paths = sorted((root / "shards").glob("*.npz"))
    if not paths:
        raise InputError(f"no shards in {root / 'shards'}: build it first (t2g data build --out {root})")
    manifest = read_manifest(root)
    shards = [load_shard(p) for p in paths]
    quota = quota if quota is not None else manifest.get("preset_config", {}).get("grasps_per_part")
    splits = Counter(s.split for s in shards)
    cats: dict[str, dict] = {}
    for cat in sorted({s.category for s in shards}):
        group = [s for s in shards if s.category == cat]
        parts = {}
        for p, name in enumerate(group[0].part_names):
            q = _quality(group, lambda s, p=p: s.intended == p)
            per_object = [int((s.intended == p).sum()) for s in group]
            q["min_per_object"] = min(per_object)
            q["instances_short"] = sum(n < quota for n in per_object) if quota else None
            parts[name] = q
        cats[cat] = {"objects": len(group), **_quality(group, lambda s: np.ones(len(s.vec), bool)),
                     "families": dict(sorted(Counter(s.family or "unknown" for s in group).items())), "parts": parts}
    cpu = float(sum(s.cpu_seconds for s in shards))
    total = _quality(shards, lambda s: np.ones(len(s.vec), bool))
    return {
        "data": str(root),
        "preset": manifest.get("preset"),
        "objects": len(shards),
        "objects_per_split": dict(sorted(splits.items())),
        **total,
        "quota": quota,
        "grasp_types": dict(sorted(Counter(str(t) for s in shards for t in s.types).items())),
        "build_core_seconds": cpu,
        "core_seconds_per_grasp": cpu / total["grasps"] if total["grasps"] else None,
        "categories": cats,
    }


def format_stats(stats: dict) -> str:
    """A plain-text table of ``dataset_stats``: one line per (category, part)."""
    def num(v, fmt):
        return "-" if v is None else format(v, fmt)

    lines = [
        f"{stats['data']} ({stats['preset']}): {stats['objects']} objects {stats['objects_per_split']}, "
        f"{stats['grasps']} grasps; median PD {num(stats['pd_cm_median'], '.3f')} cm, "
        f"SD {num(stats['sd_cm_median'], '.2f')} cm, palmar {num(stats['palmar_share_median'], '.3f')}; "
        f"{num(stats['build_core_seconds'], '.0f')} core-s ({num(stats['core_seconds_per_grasp'], '.3f')} per grasp)",
        f"{'category':<16}{'part':<12}{'grasps':>7}{'min/obj':>8}{'short':>6}{'PD cm':>8}{'SD cm':>7}{'palmar':>8}",
    ]
    for cat, c in stats["categories"].items():
        for part, q in c["parts"].items():
            lines.append(f"{cat:<16}{part:<12}{q['grasps']:>7}{q['min_per_object']:>8}"
                         f"{num(q['instances_short'], 'd'):>6}{num(q['pd_cm_median'], '.3f'):>8}"
                         f"{num(q['sd_cm_median'], '.2f'):>7}{num(q['palmar_share_median'], '.3f'):>8}")
    return "\n".join(lines)
