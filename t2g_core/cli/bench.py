"""``t2g bench``: latency (p50/p95, per stage), throughput and peak memory of ``synthesize``."""
from __future__ import annotations

import argparse
import sys
from dataclasses import replace

from t2g_core.cli.output import write_json


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "bench", help="latency, throughput and peak memory of synthesize() and its baselines",
        description="Times synthesize() on a procedural mug cloud (2,048 points, 'grasp the handle of "
        "the mug', 20 grasps) with each settings preset (default: fast, then paper) against the vae and "
        "no_opt baselines, all interleaved in one run; throughput of the first preset at 1/20/64/256 grasps.",
    )
    p.add_argument("--json", default=None, help="write the result JSON here ('-' = stdout)")
    p.add_argument("--num-runs", type=int, default=None, help="timed runs per latency (default 20; --quick 3)")
    p.add_argument("--warmup", type=int, default=None, help="untimed runs first (default 3; --quick 1)")
    p.add_argument("--checkpoints", default=None, help="checkpoint folder (default: $T2G_CHECKPOINT_DIR or shipped)")
    p.add_argument("--quick", action="store_true", help="fewer runs (3 timed, 1 warm-up, 1 per throughput size)")
    p.add_argument("--num-grasps", type=int, default=20, help="grasps per call for the latency (default 20)")
    p.add_argument("--presets", default="fast,paper",
                   help="settings presets timed, comma-separated; the first also gives the throughput "
                   "(default fast,paper)")
    p.add_argument("--opt-iterations", type=int, default=None,
                   help="optimisation iterations in every preset timed (default: each preset's)")
    p.add_argument("--diffusion-steps", type=int, default=None,
                   help="reverse diffusion steps in every preset timed (default: each preset's)")
    p.add_argument("--candidates-per-grasp", type=int, default=None,
                   help="grasps optimised per grasp returned, in every preset timed (default: each preset's)")
    p.add_argument("--hold-check", action="store_true", help="every call runs the pipeline's hold check")
    p.add_argument("--device", default="cpu", help="cpu, cuda or cuda:N")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from t2g_core.bench import QUICK, BenchOptions, format_table, run_bench
    from t2g_core.pipeline.presets import parse_presets

    base = QUICK if args.quick else BenchOptions()
    changes = {"num_runs": args.num_runs, "warmup": args.warmup, "opt_iterations": args.opt_iterations,
               "diffusion_steps": args.diffusion_steps, "candidates_per_grasp": args.candidates_per_grasp}
    opts = replace(base, num_grasps=args.num_grasps, device=args.device, presets=parse_presets(args.presets),
                   hold_check=args.hold_check,
                   **{k: v for k, v in changes.items() if v is not None})
    result = run_bench(opts, args.checkpoints, progress=not args.no_progress)
    print(format_table(result), file=sys.stderr if args.json == "-" else sys.stdout)
    write_json(result, args.json)
    return 0
