"""``--executor ray`` builds the same shards as the local processes for a seed (a real local Ray instance)."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from t2g_core.data.build import build_dataset
from t2g_core.data.plan import plan_jobs
from t2g_core.data.shards import load_shard, shard_path
from t2g_core.errors import InputError

ray = pytest.importorskip("ray", reason="Ray is an optional extra (text2grasp_ros[ray]); not installed here")

# Timings vary; the build key hashes the preset, which here has one object fewer.
NOT_COMPARED = {"seconds", "cpu_seconds", "key"}


def test_ray_shards_equal_local_shards(built, small_preset, tmp_path):
    local_dir, _ = built
    # The train object alone: a job's shard depends on (seed, category, split, instance) only.
    preset = replace(small_preset, instances={"train": 1})
    manifest = build_dataset(preset, tmp_path, workers=1, seed=3, progress=False, executor="ray")
    assert manifest["timing"]["executor"] == "ray" and not ray.is_initialized()
    local, remote = np.load(local_dir / "train.npz"), np.load(tmp_path / "train.npz")
    assert sorted(local.files) == sorted(remote.files)
    for name in local.files:  # identical train split file
        assert np.array_equal(local[name], remote[name]), name
    assert plan_jobs(preset)
    for job in plan_jobs(preset):
        a, b = load_shard(shard_path(local_dir, job.obj_id)), load_shard(shard_path(tmp_path, job.obj_id))
        for name, value in vars(a).items():
            if name not in NOT_COMPARED:
                other = getattr(b, name)
                assert (np.array_equal(value, other) if isinstance(value, np.ndarray) else value == other), name


def test_executor_arguments_are_checked(small_preset, tmp_path):
    with pytest.raises(InputError, match="executor"):
        build_dataset(small_preset, tmp_path, executor="dask")
    with pytest.raises(InputError, match="--executor ray"):
        build_dataset(small_preset, tmp_path, address="auto")
