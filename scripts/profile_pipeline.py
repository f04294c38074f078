"""Profile ``Text2Grasp.synthesize``: per-stage wall and CPU times, then the op hot spots.

Runs the pipeline on a procedural object (default: a mug, "grasp the handle
of the mug", 20 grasps, the ``--preset`` settings, default fast) ``--runs`` times after warm-up runs,
prints the p50 / p95 of every stage (wall seconds) and of the process CPU
time per run (less sensitive than wall time to other jobs on a shared
machine), then, unless ``--no-ops``, the thread CPU time of one denoiser
call and of one optimisation iteration and their top ops under
``torch.profiler`` (self time; the profiler's clock is wall time, so on a
busy machine read the shares, not the absolute numbers).

usage: python scripts/profile_pipeline.py [--checkpoints DIR] [--runs N] [--threads N (1; 0: torch's)]
       [--preset fast|paper] [--grasps G] [--category mug] [--prompt TEXT] [--no-ops] [--json PATH]
"""
from __future__ import annotations

import argparse
import time

import numpy as np
import torch
from tqdm import tqdm

from t2g_core import Text2Grasp
from t2g_core.bench.synthesis import p50_p95
from t2g_core.cli.output import write_json
from t2g_core.data.objects import generate_object
from t2g_core.domain.schema import GRASP_DIM
from t2g_core.geometry.sampling import sample_surface
from t2g_core.models.blocks import condition_index
from t2g_core.models.diffusion.sampler import prepare_denoiser
from t2g_core.models.diffusion.schedule import DiffusionSchedule
from t2g_core.optim import build_object_field
from t2g_core.optim.contact_opt import energy, tip_index, total_energy
from t2g_core.pipeline.text2grasp import PipelineConfig


def _stage_table(timings: list[dict[str, float]], cpu: list[float]) -> dict[str, dict[str, float]]:
    table = {k: p50_p95([t[k] for t in timings]) for k in timings[0]}
    table["cpu_total"] = p50_p95(cpu)
    return table


def _print_ops(title: str, fn, rows: int, repeats: int = 20) -> None:
    from torch.profiler import ProfilerActivity, profile

    fn()
    cpu = []
    for _ in range(repeats):
        c0 = time.thread_time()
        fn()
        cpu.append(time.thread_time() - c0)
    with profile(activities=[ProfilerActivity.CPU]) as prof:
        for _ in range(repeats):
            fn()
    print(f"\n== {title}: thread CPU p50 {np.median(cpu) * 1e3:.2f} ms per call; ops over {repeats} calls")
    print(prof.key_averages().table(sort_by="self_cpu_time_total", row_limit=rows))


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--checkpoints", default=None, help="checkpoint folder (default: shipped)")
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--warmup", type=int, default=2)
    ap.add_argument("--threads", type=int, default=1,
                    help="PipelineConfig.num_threads: torch threads while a request runs (0: leave torch's)")
    ap.add_argument("--grasps", type=int, default=20)
    ap.add_argument("--preset", choices=("fast", "paper"), default="fast", help="settings preset (default fast)")
    ap.add_argument("--category", default="mug")
    ap.add_argument("--prompt", default="grasp the handle of the mug")
    ap.add_argument("--rows", type=int, default=15, help="ops listed per profile")
    ap.add_argument("--no-ops", action="store_true", help="skip the torch.profiler tables")
    ap.add_argument("--json", default=None, help="write the stage table here (- for stdout)")
    args = ap.parse_args(argv)

    pipe = Text2Grasp.from_pretrained(args.checkpoints, config=PipelineConfig(num_threads=args.threads or None),
                                      preset=args.preset)
    cloud = sample_surface(generate_object(args.category, 3), 5000, seed=1).points
    timings, cpu = [], []
    for i in tqdm(range(args.warmup + args.runs), desc="synthesize"):
        c0 = time.process_time()
        res = pipe.synthesize(cloud, args.prompt, args.grasps, seed=i)
        if i >= args.warmup:
            cpu.append(time.process_time() - c0)
            timings.append(res.timings)
    table = _stage_table(timings, cpu)
    print(f"torch threads {torch.get_num_threads()} (synthesize runs with {pipe.config.num_threads or 'those'}), "
          f"{args.grasps} grasps, {args.runs} warm runs, preset {args.preset}")
    print(f"{'stage':<10} {'p50 s':>8} {'p95 s':>8}")
    for k, v in table.items():
        print(f"{k:<10} {v['p50']:8.3f} {v['p95']:8.3f}")
    print("contact parts:", ", ".join(f"{p}: {n}" for p, n in
                                      zip(*np.unique(res.scores["contact_part"], return_counts=True))))
    print(f"penetration_cm: median {np.median(res.scores['penetration_cm']):.3f}")

    if not args.no_ops:
        if pipe.config.num_threads:
            torch.set_num_threads(pipe.config.num_threads)  # as synthesize runs
        model = pipe.generator
        with torch.no_grad():
            pts = torch.as_tensor(cloud[:model.cfg.condition.num_points] - cloud.mean(0),
                                  dtype=torch.float32)[None]
            cond = model.encode(pts, pipe.text_encoder.encode([args.prompt]))
        schedule = DiffusionSchedule.from_config(model.cfg.schedule)
        run = prepare_denoiser(model, cond, schedule.timesteps, condition_index(cond, args.grasps))
        g = torch.randn(args.grasps, GRASP_DIM)
        with torch.no_grad():
            _print_ops("one denoiser call (prepared condition)", lambda: run(g, 50), args.rows)

        field = build_object_field(cloud[:pipe.config.field_points])
        p = torch.as_tensor(res.pose).requires_grad_(True)
        b = torch.as_tensor(res.betas).requires_grad_(True)
        t = torch.as_tensor(res.transl).requires_grad_(True)
        f = torch.as_tensor(res.fingers, dtype=torch.float32)
        cfg = pipe.config.optim
        tips = tip_index(pipe._skin)

        def iteration():
            terms = energy(pipe._skin, p, b, t, f, field, cfg, p.detach(), tips)
            total_energy(terms, cfg).sum().backward()

        _print_ops("one optimisation iteration (forward + backward)", iteration, args.rows)
    if args.json:
        write_json({"threads": pipe.config.num_threads, "preset": args.preset, "stages_s": table}, args.json)
    return table


if __name__ == "__main__":
    main()
