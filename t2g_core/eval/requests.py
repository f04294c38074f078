"""What the evaluation asks the pipeline for: input views of an object, prompts, grasps per part, seeds.

Frames: a view's points are ``canonical @ rotation.T`` (metres); grasps the
pipeline returns in the view's frame go back to the canonical frame with
``to_canonical``. Every random choice is a function of (seed, split, object,
part), so rows that differ only in their method see the same clouds, prompts
and diffusion seeds.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from t2g_core.domain import taxonomy
from t2g_core.geometry import views
from t2g_core.domain.schema import SPLITS
from t2g_core.errors import InputError
from t2g_core.eval.free_prompts import sample_free_prompt
from t2g_core.eval.objects import EvalObject
from t2g_core.eval.rows import PROMPT_STYLES
from t2g_core.geometry.sampling import sample_surface
from t2g_core.text.paraphrase import sample_prompt

PARTIAL_SOURCE_POINTS = 4096  # dense cloud the camera's visible points are taken from
_VIEW_TAG = {"canonical": 0, "rotated": 1, "partial": 2}
_PROMPT_TAG, _SEED_TAG = 3, 4


@dataclass
class View:
    """An input cloud: points (N, 3) m in the view frame, rotation (3, 3) from canonical to view."""

    points: np.ndarray
    rotation: np.ndarray

    def to_canonical(self, arr: np.ndarray) -> np.ndarray:
        """Positions (..., 3) m in the view frame mapped back to the canonical frame (R^T x)."""
        return np.asarray(arr, dtype=np.float64) @ self.rotation


def _rng(seed: int, split: str, obj: EvalObject, *tags: int) -> np.random.Generator:
    return np.random.default_rng([int(seed), SPLITS.index(split), obj.index, *tags])


def part_counts(num_parts: int, num_grasps: int) -> np.ndarray:
    """Grasps per part (num_parts,) when prompt i names part i % num_parts, for i < num_grasps."""
    return np.bincount(np.arange(num_grasps) % num_parts, minlength=num_parts)


def input_view(obj: EvalObject, kind: str, split: str, seed: int, num_points: int = 2048) -> View:
    """The input cloud of ``obj`` for a view ``kind`` ("canonical", "rotated", "partial").

    canonical: ``num_points`` sampled from the mesh; rotated: that same cloud under
    a uniformly random rotation; partial: the points of a denser sample that a
    camera at a random viewpoint sees (hidden point removal), in the canonical frame.
    """
    base = _rng(seed, split, obj, _VIEW_TAG["canonical"])
    if kind == "partial":
        rng = _rng(seed, split, obj, _VIEW_TAG["partial"])
        dense = sample_surface(obj.mesh, max(num_points, PARTIAL_SOURCE_POINTS), seed=int(rng.integers(2**31)))
        visible = views.hidden_point_removal(dense.points, views.random_viewpoint(dense.points, rng))
        return View(dense.points[visible], np.eye(3))
    cloud = sample_surface(obj.mesh, num_points, seed=int(base.integers(2**31))).points
    if kind == "rotated":
        rot = views.random_rotation(_rng(seed, split, obj, _VIEW_TAG["rotated"]))
        return View(cloud @ rot.T, rot)
    return View(cloud, np.eye(3))


def prompt_for(obj: EvalObject, part: int, style: str, seed: int, split: str) -> str:
    """The prompt naming part ``part`` of ``obj`` in ``style`` (``rows.PROMPT_STYLES``): the template,
    a held-out paraphrase of the bank ("heldout") or a hand-written free phrasing ("free")."""
    name = obj.part_names[part]
    if style == "template":
        return taxonomy.template_prompt(obj.category, name)
    rng = _rng(seed, split, obj, _PROMPT_TAG, part)
    if style == "free":
        return sample_free_prompt(obj.category, name, rng)
    if style == "heldout":
        return sample_prompt(obj.category, name, style="heldout", rng=rng)
    raise InputError(f"unknown prompt style {style!r}; choose one of {', '.join(PROMPT_STYLES)}")


def request_seed(obj: EvalObject, part: int, seed: int, split: str) -> int:
    """The pipeline seed of the request for ``part`` of ``obj`` (the same in every row)."""
    return int(_rng(seed, split, obj, _SEED_TAG, part).integers(2**31))


def gt_selection(obj: EvalObject, num_grasps: int) -> np.ndarray:
    """Indices into ``obj.gt_vec`` of up to ``num_grasps`` ground-truth grasps, cycling over its parts."""
    per_part = [np.flatnonzero(obj.gt_part == p) for p in range(len(obj.part_names))]
    order = [int(ids[r]) for r in range(max((len(i) for i in per_part), default=0))
             for ids in per_part if r < len(ids)]
    return np.asarray(order[:num_grasps], dtype=np.int64)
