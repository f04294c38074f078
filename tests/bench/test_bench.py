"""`t2g bench --quick`: the JSON keys of INTERFACES.md, sane numbers, the readable table."""
import json

import numpy as np
import pytest

from t2g_core.bench import BenchOptions, format_table, mug_cloud
from t2g_core.cli import main
from t2g_core.errors import InputError

# INTERFACES.md, "JSON of t2g bench".
TOP_KEYS = ["device", "num_grasps", "latency_s", "stages_s", "throughput_grasps_per_s", "peak_rss_mb", "baselines",
            "options"]  # options: an extension


def test_quick_bench_json_schema(checkpoints, tmp_path, capsys):
    path = tmp_path / "bench.json"
    rc = main(["bench", "--quick", "--num-runs", "2", "--warmup", "1", "--num-grasps", "4", "--opt-iterations", "2",
               "--diffusion-steps", "3", "--candidates-per-grasp", "1", "--checkpoints", str(checkpoints),
               "--no-progress", "--json", str(path)])
    assert rc == 0
    result = json.loads(path.read_text())
    assert list(result) == TOP_KEYS
    assert result["device"] == "cpu" and result["num_grasps"] == 4
    assert result["options"]["candidates_per_grasp"] == 1 and result["options"]["opt_iterations"] == 2
    lat = result["latency_s"]
    assert list(lat) == ["p50", "p95"] and 0 < lat["p50"] <= lat["p95"]
    stages = result["stages_s"]
    assert {"segment", "diffusion", "optimise", "score", "total"} <= set(stages)
    assert max(stages.values()) == stages["total"] <= lat["p95"] * 1.01  # each run's stages lie within its total
    assert list(result["throughput_grasps_per_s"]) == ["1", "20", "64", "256"]
    assert all(v > 0 for v in result["throughput_grasps_per_s"].values())
    assert result["peak_rss_mb"] > 100  # torch and the models alone take more
    assert set(result["baselines"]) == {"vae", "no_opt"}
    for b in result["baselines"].values():
        assert list(b) == ["latency_s"] and 0 < b["latency_s"]["p50"] <= b["latency_s"]["p95"]
    printed = capsys.readouterr().out
    assert printed.strip() == format_table(result)
    assert "baseline vae" in printed and "p95" in printed


def test_mug_cloud_is_the_documented_input():
    pts = mug_cloud(2048, 0)
    assert pts.shape == (2048, 3) and np.isfinite(pts).all()
    assert np.array_equal(pts, mug_cloud(2048, 0))
    assert 0.05 < np.ptp(pts, axis=0).max() < 0.3  # a mug-sized object, metres


def test_bad_options_raise_input_error():
    with pytest.raises(InputError):
        BenchOptions(num_runs=0)
    with pytest.raises(InputError):
        BenchOptions(num_grasps=2000)
