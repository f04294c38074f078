"""`t2g train` in-process, and under torchrun with two CPU processes (gloo)."""
import json
import os
import subprocess
import sys
from pathlib import Path

import torch

from t2g_core.cli import main


def cli_args(kind, data, out, overrides, *extra):
    args = ["train", kind, "--data", str(data), "--out", str(out), "--epochs", "1", "--batch-size", "8",
            "--lr", "1e-3", "--no-progress"]
    for o in overrides[kind]:
        args += ["--set", o]
    return args + list(extra)


def test_cli_trains_and_writes_the_summary(tiny_data, model_overrides, tmp_path, capsys):
    rc = main(cli_args("vae", tiny_data, tmp_path / "out", model_overrides, "--partial-prob", "0.5",
                       "--no-rotate", "--json", str(tmp_path / "summary.json")))
    assert rc == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["kind"] == "vae" and len(summary["epochs"]) == 1 and summary["world_size"] == 1
    meta = torch.load(tmp_path / "out" / "model.pt", weights_only=True)["meta"]
    assert meta["view"]["rotate"] is False and meta["view"]["partial_prob"] == 0.5
    assert "model written to" in capsys.readouterr().out


def test_cli_reports_bad_input_with_exit_code_2(tmp_path, model_overrides, capsys):
    assert main(cli_args("diffusion", tmp_path / "missing", tmp_path / "out", model_overrides)) == 2
    assert "no split file" in capsys.readouterr().err
    assert main(["train", "segnet", "--data", str(tmp_path), "--out", str(tmp_path), "--set", "nonsense"]) == 2


def test_torchrun_two_cpu_processes(tiny_data, model_overrides, tmp_path):
    t2g = Path(sys.executable).with_name("t2g")
    cmd = [sys.executable, "-m", "torch.distributed.run", "--standalone", "--nproc_per_node", "2", str(t2g),
           *cli_args("diffusion", tiny_data, tmp_path / "out", model_overrides, "--json", str(tmp_path / "s.json"),
                     "--grasps-per-cloud", "4")]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=240, env=env)
    assert proc.returncode == 0, proc.stderr[-3000:]
    summary = json.loads((tmp_path / "s.json").read_text())
    assert summary["world_size"] == 2 and summary["rank"] == 0
    ckpt = torch.load(tmp_path / "out" / "last.pt", weights_only=True)
    assert len(ckpt["rng"]) == 2  # both ranks' RNG states for an exact resume
    # Each rank trained on half the items: 12 items of 4 grasps, 2 items per step -> 3 steps per rank.
    assert summary["epochs"][0]["steps"] == 6
