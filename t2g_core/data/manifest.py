"""The ``manifest.json`` of a built dataset: counts, quality of the kept grasps, provenance, hash.

Quality figures pool every kept grasp (all splits) unless they say
otherwise; the filter funnel counts candidates over the whole build.
"""
from __future__ import annotations

import platform
from collections import Counter

import numpy as np
import torch
import trimesh

import t2g_core
from t2g_core.domain.schema import SPLITS
from t2g_core.data.shards import COUNT_FIELDS, Shard
from t2g_core.metrics import diversity


def _stat(values: np.ndarray, fn) -> float | None:
    return float(fn(values)) if len(values) else None


def counts_by_split(shards: list[Shard]) -> dict:
    """split -> {"objects", "grasps", "categories": {cat: {"objects", "grasps", "parts": {part: grasps}}}}."""
    out: dict = {}
    for split in SPLITS:
        group = [s for s in shards if s.split == split]
        cats: dict = {}
        for s in group:
            c = cats.setdefault(s.category, {"objects": 0, "grasps": 0, "parts": {p: 0 for p in s.part_names}})
            c["objects"] += 1
            c["grasps"] += len(s.vec)
            for p, n in Counter(int(i) for i in s.part).items():
                c["parts"][s.part_names[p]] += n
        out[split] = {"objects": len(group), "grasps": int(sum(len(s.vec) for s in group)), "categories": cats}
    return out


def quality(shards: list[Shard], grasps_per_part: int) -> dict:
    """Quality statistics of the kept grasps and the filter funnel (see the keys)."""
    pd = np.concatenate([s.pd_cm for s in shards]) if shards else np.zeros(0)
    sd = np.concatenate([s.sd_cm for s in shards]) if shards else np.zeros(0)
    palmar = np.concatenate([s.palmar for s in shards]) if shards else np.zeros(0)
    funnel = np.sum([s.counts.sum(axis=0) for s in shards], axis=0) if shards else np.zeros(len(COUNT_FIELDS))
    f = dict(zip(COUNT_FIELDS, (int(v) for v in funnel)))
    kept = int(sum(len(s.vec) for s in shards))
    short = sum(int((np.bincount(s.intended.astype(np.int64), minlength=len(s.part_names)) < grasps_per_part).sum())
                for s in shards)
    by_cat: dict[str, list[np.ndarray]] = {}
    for s in shards:
        if len(s.joints):
            by_cat.setdefault(s.category, []).append(s.joints)
    entropy = {c: diversity(np.concatenate(j))[0] for c, j in sorted(by_cat.items())}
    all_joints = [j for js in by_cat.values() for j in js]
    if all_joints:
        entropy["overall"] = diversity(np.concatenate(all_joints))[0]
    types = Counter(str(t) for s in shards for t in s.types)
    return {
        "pd_cm_median": _stat(pd, np.median),
        "pd_cm_mean": _stat(pd, np.mean),
        "pd_cm_max": _stat(pd, np.max),
        "sd_cm_median": _stat(sd, np.median),
        "sd_cm_mean": _stat(sd, np.mean),
        "sd_cm_std": _stat(sd, np.std),
        # Among grasps that reached the labeller: share it assigned to the part they aimed at.
        "labeller_agreement_pct": 100.0 * f["label"] / f["palmar"] if f["palmar"] else None,
        "palmar_share_median": _stat(palmar, np.median),
        "palmar_share_min": _stat(palmar, np.min),
        "acceptance_rate_pct": 100.0 * kept / f["candidates"] if f["candidates"] else None,
        "simulation_pass_pct": 100.0 * f["simulation"] / f["simulated"] if f["simulated"] else None,
        "funnel": f,
        "diversity_entropy": entropy,
        "grasp_types": dict(sorted(types.items())),
        "parts_short_of_quota": short,
    }


def versions() -> dict:
    """Versions of the code and the libraries that shape the data."""
    return {
        "t2g_core": t2g_core.__version__,
        "torch": torch.__version__,
        "numpy": np.__version__,
        "trimesh": trimesh.__version__,
        "python": platform.python_version(),
    }
