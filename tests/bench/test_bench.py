"""`t2g bench --quick`: the JSON keys of INTERFACES.md, sane numbers, the readable table."""
import json

import numpy as np
import pytest

from t2g_core.bench import BenchOptions, format_table, mug_cloud
from t2g_core.cli import main
from t2g_core.errors import InputError

# INTERFACES.md, "JSON of t2g bench".
TOP_KEYS = ["device", "device_info", "num_grasps", "num_points", "preset", "latency_s", "stages_s",
            "throughput_grasps_per_s", "throughput_call_s", "throughput_fit", "peak_rss_mb", "presets", "baselines",
            "ratios", "options"]


def test_quick_bench_json_schema(checkpoints, tmp_path, capsys):
    path = tmp_path / "bench.json"
    rc = main(["bench", "--quick", "--num-runs", "2", "--warmup", "1", "--num-grasps", "4", "--opt-iterations", "2",
               "--diffusion-steps", "3", "--candidates-per-grasp", "1", "--checkpoints", str(checkpoints),
               "--no-progress", "--json", str(path)])
    assert rc == 0
    result = json.loads(path.read_text())
    assert list(result) == TOP_KEYS
    assert result["device"] == "cpu" and result["num_grasps"] == 4 and result["num_points"] == 2048
    assert result["device_info"]["device"] == "cpu" and result["device_info"]["name"]
    assert result["options"]["candidates_per_grasp"] == 1 and result["options"]["opt_iterations"] == 2
    # both presets timed in the one run; the headline is the first (fast, the default)
    assert result["preset"] == "fast" and list(result["presets"]) == ["fast", "paper"]
    assert result["latency_s"] == result["presets"]["fast"]["latency_s"]
    for name, p in result["presets"].items():
        assert p["settings"]["name"] == name and 0 < p["latency_s"]["p50"] <= p["latency_s"]["p95"]
    assert set(result["ratios"]) == {"fast_over_vae", "fast_over_no_opt", "paper_over_fast"}
    assert result["ratios"]["paper_over_fast"] == pytest.approx(
        result["presets"]["paper"]["latency_s"]["p50"] / result["latency_s"]["p50"])
    call_s = result["throughput_call_s"]
    for size, rate in result["throughput_grasps_per_s"].items():
        assert rate == pytest.approx(int(size) / call_s[size])
    assert set(result["throughput_fit"]) == {"fixed_s", "per_grasp_s", "max_rel_residual"}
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
    assert "baseline vae" in printed and "preset paper" in printed and "p95" in printed


def test_bench_cli_refuses_unknown_presets_and_absent_cuda(checkpoints, capsys):
    import torch

    assert main(["bench", "--presets", "fast,turbo", "--checkpoints", str(checkpoints), "--no-progress"]) == 2
    assert "turbo" in capsys.readouterr().err
    if not torch.cuda.is_available():
        assert main(["bench", "--quick", "--device", "cuda", "--checkpoints", str(checkpoints), "--no-progress"]) == 2
        assert "CUDA is not available" in capsys.readouterr().err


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
    with pytest.raises(InputError):
        BenchOptions(presets=())
