"""The objects a build makes: one job per (category, split, instance), its randomness and its object.

Every (category, split, instance) of a preset is one job; its object comes
from ``generate_object(category, instance_seed)`` with ``instance_seeds`` of
``t2g_core.domain.splits`` and is centred at the centroid of its stored
surface samples (``t2g_core.domain.schema``). Each job's randomness comes
from ``(seed, category, split, instance)`` only, so a build is the same for
any number of workers, after a resume and when restored from a grasp bank.
"""
from __future__ import annotations

import zlib
from dataclasses import dataclass

import numpy as np

from t2g_core.data.objects import generate_object
from t2g_core.data.presets import BuildPreset
from t2g_core.domain.schema import NUM_SURFACE_POINTS, SPLITS
from t2g_core.domain.splits import instance_seeds
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.geometry.sampling import sample_surface


@dataclass(frozen=True)
class ObjectJob:
    """One object to build: category, split, index within the split, generator seed, id."""

    category: str
    split: str
    index: int
    instance_seed: int

    @property
    def obj_id(self) -> str:
        return f"{self.category}-{self.split}-{self.index:03d}"


def plan_jobs(preset: BuildPreset) -> list[ObjectJob]:
    """Every object of ``preset``, in dataset order (split, then category, then instance)."""
    jobs = []
    for split in SPLITS:
        cats = preset.unseen if split == "unseen" else preset.categories
        for cat in cats:
            for i, s in enumerate(instance_seeds(cat, split, preset.instances.get(split, 0))):
                jobs.append(ObjectJob(cat, split, i, s))
    return jobs


def job_rng(seed: int, job: ObjectJob) -> np.random.Generator:
    """The job's random generator, a function of (seed, category, split, instance) only."""
    return np.random.default_rng([seed, zlib.crc32(job.category.encode()), SPLITS.index(job.split), job.index])


def centred_object(job: ObjectJob, rng: np.random.Generator) -> tuple[PartMesh, np.ndarray, np.ndarray, np.ndarray]:
    """The job's mesh and NUM_SURFACE_POINTS labelled surface samples, centred on the samples' centroid."""
    mesh = generate_object(job.category, job.instance_seed)
    surf = sample_surface(mesh, NUM_SURFACE_POINTS, seed=int(rng.integers(2**31)))
    centre = surf.points.mean(axis=0)
    mesh = PartMesh(mesh.vertices - centre, mesh.faces, mesh.face_labels, mesh.part_names, mesh.category, mesh.family)
    return mesh, surf.points - centre, surf.normals, surf.labels
