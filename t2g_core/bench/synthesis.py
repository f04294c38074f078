"""``run_bench``: latency, per-stage time, throughput and peak memory of ``Text2Grasp.synthesize``.

The workload is the product's default request: a procedural mug cloud
(2,048 points sampled from ``generate_object("mug", 0)``, metres), the prompt
"grasp the handle of the mug", 20 grasps. Every settings preset named in
``BenchOptions.presets`` (default: ``fast``, the pipeline's default, then
``paper``) is timed, and so are the baselines, on the same cloud in the
same process: "vae" (the CVAE generator, no optimisation) and "no_opt"
(TextGraspDiff with the first preset's sampler, no optimisation). The timed
calls of all of them are interleaved (one of each in turn), so that a
machine whose load changes during the run slows them alike. Throughput is
the first preset's, at 1 / 20 / 64 / 256 grasps per call, with a
least-squares fit of call time = fixed + per-grasp cost.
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
from t2g_core.pipeline.device import check_device, describe_device
from t2g_core.pipeline.presets import get_preset

PROMPT = "grasp the handle of the mug"
THROUGHPUT_SIZES = (1, 20, 64, 256)
# name -> (generator, opt_mode) of each baseline
BASELINES = {"vae": ("vae", "none"), "no_opt": ("diffusion", "none")}


@dataclass(frozen=True)
class BenchOptions:
    """num_runs timed calls after ``warmup`` untimed ones (each preset and baseline);
    throughput_runs timed calls per batch size in ``THROUGHPUT_SIZES``; presets: the settings
    presets timed, the first also for the headline latency and the throughput;
    opt_iterations / diffusion_steps / candidates_per_grasp: None keeps each preset's, a value
    overrides it in every preset timed; hold_check: every call runs the pipeline's hold check."""

    num_runs: int = 20
    warmup: int = 3
    num_grasps: int = 20
    throughput_runs: int = 2
    num_points: int = 2048
    presets: tuple[str, ...] = ("fast", "paper")
    opt_iterations: int | None = None
    diffusion_steps: int | None = None
    candidates_per_grasp: int | None = None
    hold_check: bool = False
    device: str = "cpu"
    seed: int = 0

    def __post_init__(self) -> None:
        if self.num_runs < 1 or self.warmup < 0 or self.throughput_runs < 1:
            raise InputError("num_runs and throughput_runs must be >= 1 and warmup >= 0")
        if not 1 <= self.num_grasps <= 1024 or self.num_points < 100:
            raise InputError("num_grasps must lie in 1..1024 and num_points be >= 100")
        if not self.presets:
            raise InputError("time at least one settings preset")
        for name in self.presets:
            get_preset(name)


QUICK = BenchOptions(num_runs=3, warmup=1, throughput_runs=1)


def mug_cloud(num_points: int = 2048, seed: int = 0) -> np.ndarray:
    """(num_points, 3) m: the benchmark's input, sampled from a procedural mug."""
    return sample_surface(generate_object("mug", seed), num_points, seed=seed).points


def peak_rss_mb() -> float:
    """Peak resident memory of this process so far, MB (``ru_maxrss`` is KiB on Linux)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def p50_p95(values: list[float]) -> dict[str, float | None]:
    """{"p50", "p95"} of ``values`` (None for both when there are none)."""
    if not len(values):
        return {"p50": None, "p95": None}
    p50, p95 = np.percentile(np.asarray(values, dtype=np.float64), [50, 95])
    return {"p50": float(p50), "p95": float(p95)}


def _call(pipe, points, opts: BenchOptions, num: int, seed: int, preset: str, opt_mode=None):
    """One timed ``synthesize``: (wall s, its stage timings)."""
    start = time.perf_counter()
    res = pipe.synthesize(points, PROMPT, num, seed=seed, opt_mode=opt_mode, preset=preset,
                          opt_iterations=opts.opt_iterations, diffusion_steps=opts.diffusion_steps,
                          candidates_per_grasp=opts.candidates_per_grasp, hold_check=opts.hold_check)
    return time.perf_counter() - start, res.timings


def _linear_fit(sizes, seconds) -> dict[str, float]:
    """Least-squares call time = fixed_s + per_grasp_s * grasps, and the worst relative residual."""
    n, t = np.asarray(sizes, float), np.asarray(seconds, float)
    per, fixed = np.polyfit(n, t, 1)
    return {"fixed_s": float(fixed), "per_grasp_s": float(per),
            "max_rel_residual": float(np.max(np.abs(fixed + per * n - t) / t))}


def run_bench(opts: BenchOptions = BenchOptions(), checkpoints: str | Path | None = None,
              *, progress: bool = True) -> dict:
    """The JSON of ``t2g bench`` (docs/INTERFACES.md): seconds, grasps per second, MB.

    {"device", "device_info", "num_grasps", "num_points", "preset", "latency_s": {"p50", "p95"},
    "stages_s": {stage: p50}, "throughput_grasps_per_s": {"1", "20", "64", "256"},
    "throughput_call_s", "throughput_fit", "peak_rss_mb",
    "presets": {name: {"latency_s", "stages_s", "settings"}},
    "baselines": {name: {"latency_s"}}, "ratios", "options"}; latency_s, stages_s and the
    throughput are those of the first preset.
    """
    from t2g_core.pipeline import Text2Grasp

    device = check_device(opts.device)
    points = mug_cloud(opts.num_points, opts.seed)
    pipes = {g: Text2Grasp.from_pretrained(None if checkpoints is None else str(checkpoints), device=device,
                                           generator=g)
             for g in dict.fromkeys(["diffusion"] + [g for g, _ in BASELINES.values()])}
    head = opts.presets[0]
    # (label, pipeline, preset, opt_mode) of everything timed at num_grasps
    timed = [(p, pipes["diffusion"], p, None) for p in opts.presets]
    timed += [(f"baseline:{name}", pipes[g], head, mode) for name, (g, mode) in BASELINES.items()]
    calls = (opts.warmup + opts.num_runs) * len(timed) + opts.throughput_runs * len(THROUGHPUT_SIZES)
    walls: dict[str, list[float]] = defaultdict(list)
    stages: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    with tqdm(total=calls, desc="t2g bench", unit="call", disable=not progress) as bar:
        for i in range(opts.warmup + opts.num_runs):
            for label, pipe, preset, mode in timed:
                wall, timings = _call(pipe, points, opts, opts.num_grasps, opts.seed + i, preset, mode)
                bar.update(1)
                if i >= opts.warmup:
                    walls[label].append(wall)
                    for k, v in timings.items():
                        stages[label][k].append(float(v))
        per_call = {}
        for size in THROUGHPUT_SIZES:
            t = []
            for r in range(opts.throughput_runs):
                t.append(_call(pipes["diffusion"], points, opts, size, opts.seed + r, head)[0])
                bar.update(1)
            per_call[str(size)] = float(np.median(t))
    presets = {p: {"latency_s": p50_p95(walls[p]), "stages_s": {k: float(np.median(v)) for k, v in stages[p].items()},
                   "settings": get_preset(p).to_json()} for p in opts.presets}
    baselines = {name: {"latency_s": p50_p95(walls[f"baseline:{name}"])} for name in BASELINES}
    fast_p50 = presets[head]["latency_s"]["p50"]
    ratios = {f"{head}_over_{name}": fast_p50 / b["latency_s"]["p50"] for name, b in baselines.items()}
    ratios.update({f"{p}_over_{head}": presets[p]["latency_s"]["p50"] / fast_p50 for p in opts.presets[1:]})
    return {
        "device": device,
        "device_info": describe_device(device),
        "num_grasps": opts.num_grasps,
        "num_points": opts.num_points,
        "preset": head,
        "latency_s": presets[head]["latency_s"],
        "stages_s": presets[head]["stages_s"],
        "throughput_grasps_per_s": {k: int(k) / v for k, v in per_call.items()},
        "throughput_call_s": per_call,
        "throughput_fit": _linear_fit([int(k) for k in per_call], list(per_call.values())),
        "peak_rss_mb": peak_rss_mb(),
        "presets": presets,
        "baselines": baselines,
        "ratios": ratios,
        "options": asdict(opts),  # what was timed (None: each preset's own setting)
    }


def format_table(result: dict) -> str:
    """A readable summary of a ``run_bench`` result."""
    info = result["device_info"]
    lines = [f"t2g bench on {result['device']} ({info['name']}, {info['torch_threads']} torch threads): "
             f"{result['num_grasps']} grasps per call, {result['num_points']} points"]
    for name, p in result["presets"].items():
        lat = p["latency_s"]
        lines.append(f"  preset {name:<8} p50 {lat['p50']:8.3f} s   p95 {lat['p95']:8.3f} s")
        if name == result["preset"]:
            lines += [f"    {stage:<14} p50 {sec:8.3f} s" for stage, sec in p["stages_s"].items()]
    for name, b in result["baselines"].items():
        lines.append(f"  baseline {name:<6} p50 {b['latency_s']['p50']:8.3f} s   p95 {b['latency_s']['p95']:8.3f} s")
    lines += [f"  ratio {k}: {v:.2f}" for k, v in result["ratios"].items()]
    lines += [f"  throughput {size:>4} grasps/call: {rate:9.2f} grasps/s ({result['throughput_call_s'][size]:.3f} s)"
              for size, rate in result["throughput_grasps_per_s"].items()]
    fit = result["throughput_fit"]
    lines.append(f"  call time = {fit['fixed_s']:.3f} s + {fit['per_grasp_s'] * 1e3:.2f} ms/grasp "
                 f"(worst residual {fit['max_rel_residual'] * 100:.0f} %)")
    lines.append(f"  peak RSS {result['peak_rss_mb']:.0f} MB")
    return "\n".join(lines)
