"""Build presets of ``t2g data build``: which objects, how many grasps, how hard to try.

``tiny`` is the smallest build and what the tests use; ``default`` is the
training set (NOTES.md gives their build times).
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field

from t2g_core.domain.taxonomy import seen_categories, unseen_categories
from t2g_core.errors import choose


@dataclass(frozen=True)
class BuildPreset:
    """What to build.

    categories: seen categories (train/val/test instances of each).
    unseen: held-out categories (``unseen`` split only).
    instances: split -> instances per category (``unseen`` counts per unseen category).
    grasps_per_part: grasps kept per (instance, part); fewer when the filters leave fewer
    (0: objects only).
    candidates_per_part: hands optimised per (instance, part) in the first round
    (later rounds make up the shortfall).
    max_rounds: rounds per part while fewer than ``grasps_per_part`` survive.
    iterations: optimiser steps per round.
    """

    name: str
    categories: tuple[str, ...]
    unseen: tuple[str, ...]
    instances: dict[str, int] = field(default_factory=dict)
    grasps_per_part: int = 20
    candidates_per_part: int = 36
    max_rounds: int = 3
    iterations: int = 100

    def to_json(self) -> dict:
        return asdict(self)


PRESETS: dict[str, BuildPreset] = {
    "tiny": BuildPreset(
        "tiny", ("mug", "bottle", "knife"), ("spatula",),
        {"train": 2, "val": 1, "test": 1, "unseen": 1},
        grasps_per_part=4, candidates_per_part=12, max_rounds=2, iterations=100,
    ),
    # Objects only, no grasps: many instances for TextSegNet, which needs no grasps (minutes).
    "objects": BuildPreset(
        "objects", tuple(c.key for c in seen_categories()), tuple(c.key for c in unseen_categories()),
        {"train": 100, "val": 5, "test": 10, "unseen": 10}, grasps_per_part=0,
    ),
    # Objects only, val split only: a larger val set for choosing the pipeline's settings on (its
    # instances start with the default build's val objects; `t2g eval --split val` needs no grasps
    # for the model rows).
    "val-objects": BuildPreset(
        "val-objects", tuple(c.key for c in seen_categories()), (),
        {"train": 0, "val": 24, "test": 0, "unseen": 0}, grasps_per_part=0,
    ),
    # The sizes and budgets of the build the first shipped grasp checkpoints were trained on
    # (MODEL_CARD.md), made with the current generators and filters.
    "small": BuildPreset(
        "small", tuple(c.key for c in seen_categories()), tuple(c.key for c in unseen_categories()),
        {"train": 4, "val": 1, "test": 2, "unseen": 2},
        grasps_per_part=8, candidates_per_part=16, max_rounds=2, iterations=100,
    ),
    "default": BuildPreset(
        "default", tuple(c.key for c in seen_categories()), tuple(c.key for c in unseen_categories()),
        {"train": 50, "val": 3, "test": 3, "unseen": 6},
        grasps_per_part=20, candidates_per_part=36, max_rounds=3, iterations=80,
    ),
}


def get_preset(name: str) -> BuildPreset:
    """The preset called ``name``; InputError naming the choices otherwise."""
    return choose(PRESETS, name, "build preset")
