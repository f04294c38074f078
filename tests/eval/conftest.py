"""A small built dataset (one test mug, one unseen spatula) for the eval tests."""
from __future__ import annotations

import os

import pytest

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

from t2g_core.data.presets import BuildPreset  # noqa: E402

# The tiny preset takes ~2 minutes; one test and one unseen object exercise every row in ~20 s.
EVAL_SMALL = BuildPreset("eval_small", ("mug",), ("spatula",), {"test": 1, "unseen": 1}, grasps_per_part=2,
                         candidates_per_part=8, max_rounds=2, iterations=60)


@pytest.fixture(scope="session")
def eval_data(build_once):
    """Folder of the EVAL_SMALL dataset, built once per session."""
    return build_once(EVAL_SMALL, seed=5)[0]


# Objects only (no grasps) for the segmentation eval: builds in about a second.
SEG_SMALL = BuildPreset("seg_small", ("mug", "knife"), ("spatula",), {"test": 1, "unseen": 1}, grasps_per_part=0)


@pytest.fixture(scope="session")
def seg_data(build_once):
    """Folder of the SEG_SMALL dataset (one test mug and knife, one unseen spatula), built once per session."""
    return build_once(SEG_SMALL, seed=5)[0]
