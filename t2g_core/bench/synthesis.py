"""``run_bench``: latency, per-stage time, throughput and peak memory of ``Text2Grasp.synthesize``.

The workload is the product's default request: a procedural mug cloud
(2,048 points sampled from ``generate_object("mug", 0)``, metres), the prompt
"grasp the handle of the mug", 20 grasps, T = 100 diffusion steps and 200
optimisation iterations (the pipeline defaults). Baselines run in the same
process on the same cloud: "vae" (the CVAE generator, no optimisation) and
"no_opt" (TextGraspDiff, no optimisation).
"""
from __future__ import annotations

import resource
import time
from collections import defaultdict
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from tqdm import tqdm

from t2g_core.data.objects import generate_object
from t2g_core.errors import InputError
from t2g_core.geometry.sampling import sample_surface

PROMPT = "grasp the handle of the mug"
THROUGHPUT_SIZES = (1, 20, 64, 256)
# name -> (generator, opt_mode) of each baseline
BASELINES = {"vae": ("vae", "none"), "no_opt": ("diffusion", "none")}


@dataclass(frozen=True)
class BenchOptions:
    """num_runs timed calls after ``warmup`` untimed ones (latency and each baseline);
    throughput_runs timed calls per batch size in ``THROUGHPUT_SIZES``;
    opt_iterations / diffusion_steps / candidates_per_grasp: None keeps the pipeline defaults
    (200, T = 100, 2)."""

    num_runs: int = 20
    warmup: int = 3
    num_grasps: int = 20
    throughput_runs: int = 2
    num_points: int = 2048
    opt_iterations: int | None = None
    diffusion_steps: int | None = None
    candidates_per_grasp: int | None = None
    device: str = "cpu"
    seed: int = 0

    def __post_init__(self) -> None:
        if self.num_runs < 1 or self.warmup < 0 or self.throughput_runs < 1:
            raise InputError("num_runs and throughput_runs must be >= 1 and warmup >= 0")
        if not 1 <= self.num_grasps <= 1024 or self.num_points < 100:
            raise InputError("num_grasps must lie in 1..1024 and num_points be >= 100")


QUICK = BenchOptions(num_runs=3, warmup=1, throughput_runs=1)


def mug_cloud(num_points: int = 2048, seed: int = 0) -> np.ndarray:
    """(num_points, 3) m: the benchmark's input, sampled from a procedural mug."""
    return sample_surface(generate_object("mug", seed), num_points, seed=seed).points


def peak_rss_mb() -> float:
    """Peak resident memory of this process so far, MB (``ru_maxrss`` is KiB on Linux)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _p50_p95(seconds: list[float]) -> dict[str, float]:
    p50, p95 = np.percentile(np.asarray(seconds), [50, 95])
    return {"p50": float(p50), "p95": float(p95)}


def _timed(pipe, points, opts: BenchOptions, num: int, runs: int, bar, *, opt_mode=None, warmup: int = 0):
    """Wall times (s) of ``runs`` calls after ``warmup`` untimed ones, and the stage timings of each."""
    walls, stages = [], defaultdict(list)
    for i in range(warmup + runs):
        start = time.perf_counter()
        res = pipe.synthesize(points, PROMPT, num, seed=opts.seed + i, opt_mode=opt_mode,
                              opt_iterations=opts.opt_iterations, diffusion_steps=opts.diffusion_steps,
                              candidates_per_grasp=opts.candidates_per_grasp)
        wall = time.perf_counter() - start
        if i >= warmup:
            walls.append(wall)
            for k, v in res.timings.items():
                stages[k].append(float(v))
        bar.update(1)
    return walls, stages


def run_bench(opts: BenchOptions = BenchOptions(), checkpoints: str | Path | None = None,
              *, progress: bool = True) -> dict:
    """The JSON of ``t2g bench``: {"device", "num_grasps", "latency_s": {"p50", "p95"},
    "stages_s": {stage: p50}, "throughput_grasps_per_s": {"1", "20", "64", "256"}, "peak_rss_mb",
    "baselines": {name: {"latency_s": {"p50", "p95"}}}}; seconds, grasps per second, MB."""
    from t2g_core.pipeline import Text2Grasp

    points = mug_cloud(opts.num_points, opts.seed)
    pipes = {g: Text2Grasp.from_pretrained(None if checkpoints is None else str(checkpoints), device=opts.device,
                                           generator=g)
             for g in dict.fromkeys(["diffusion"] + [g for g, _ in BASELINES.values()])}
    calls = (opts.warmup + opts.num_runs) * (1 + len(BASELINES)) + opts.throughput_runs * len(THROUGHPUT_SIZES)
    with tqdm(total=calls, desc="t2g bench", unit="call", disable=not progress) as bar:
        walls, stages = _timed(pipes["diffusion"], points, opts, opts.num_grasps, opts.num_runs, bar,
                               warmup=opts.warmup)
        throughput = {}
        for size in THROUGHPUT_SIZES:
            t, _ = _timed(pipes["diffusion"], points, opts, size, opts.throughput_runs, bar)
            throughput[str(size)] = float(size / np.median(t))
        baselines = {}
        for name, (generator, mode) in BASELINES.items():
            t, _ = _timed(pipes[generator], points, opts, opts.num_grasps, opts.num_runs, bar,
                          opt_mode=mode, warmup=opts.warmup)
            baselines[name] = {"latency_s": _p50_p95(t)}
    return {
        "device": opts.device,
        "num_grasps": opts.num_grasps,
        "latency_s": _p50_p95(walls),
        "stages_s": {k: float(np.median(v)) for k, v in stages.items()},
        "throughput_grasps_per_s": throughput,
        "peak_rss_mb": peak_rss_mb(),
        "baselines": baselines,
        "options": asdict(opts),  # what was timed (None: the pipeline's default)
    }


def format_table(result: dict) -> str:
    """A readable summary of a ``run_bench`` result."""
    lat = result["latency_s"]
    lines = [f"t2g bench on {result['device']}: {result['num_grasps']} grasps per call",
             f"  latency          p50 {lat['p50']:8.3f} s   p95 {lat['p95']:8.3f} s"]
    lines += [f"    {stage:<14} p50 {sec:8.3f} s" for stage, sec in result["stages_s"].items()]
    for name, b in result["baselines"].items():
        lines.append(f"  baseline {name:<7} p50 {b['latency_s']['p50']:8.3f} s   p95 {b['latency_s']['p95']:8.3f} s")
    lines += [f"  throughput {size:>4} grasps/call: {rate:9.2f} grasps/s"
              for size, rate in result["throughput_grasps_per_s"].items()]
    lines.append(f"  peak RSS {result['peak_rss_mb']:.0f} MB")
    return "\n".join(lines)
