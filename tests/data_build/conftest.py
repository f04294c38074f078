"""A small dataset built once per test session (in-process, ~20 s) for the data-build tests."""
from __future__ import annotations

import os

import pytest

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

from t2g_core.data.build import build_dataset  # noqa: E402
from t2g_core.data.presets import BuildPreset  # noqa: E402

# Two mugs (train, val): enough to exercise every stage; the real presets only add objects.
SMALL = BuildPreset("small", ("mug",), (), {"train": 1, "val": 1}, grasps_per_part=2, candidates_per_part=8,
                    max_rounds=2, iterations=60)


@pytest.fixture(scope="session")
def small_preset() -> BuildPreset:
    return SMALL


@pytest.fixture(scope="session")
def built(tmp_path_factory) -> tuple:
    """(dataset folder, manifest) of the SMALL preset."""
    out = tmp_path_factory.mktemp("small_dataset")
    manifest = build_dataset(SMALL, out, workers=0, seed=3, progress=False)
    return out, manifest


@pytest.fixture(scope="session")
def hand():
    from t2g_core.hand import load_hand

    return load_hand("openhand")
