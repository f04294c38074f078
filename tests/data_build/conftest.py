"""A small dataset built once per test session (in-process, ~20 s) for the data-build tests."""
from __future__ import annotations

import os

import pytest

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

from t2g_core.data.presets import BuildPreset  # noqa: E402

# Two mugs (train, val): enough to exercise every stage; the real presets only add objects.
SMALL = BuildPreset("small", ("mug",), (), {"train": 1, "val": 1}, grasps_per_part=2, candidates_per_part=8,
                    max_rounds=2, iterations=60)


@pytest.fixture(scope="session")
def small_preset() -> BuildPreset:
    return SMALL


@pytest.fixture(scope="session")
def built(build_once) -> tuple:
    """(dataset folder, manifest) of the SMALL preset; tests read it, never write into it."""
    return build_once(SMALL, seed=3)


@pytest.fixture(scope="session")
def hand():
    from t2g_core.hand import load_hand

    return load_hand("openhand")
