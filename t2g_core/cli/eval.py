"""``t2g eval``: the paper's tables on a built dataset's test split (JSON, markdown, picture);
``t2g eval --segmentation``: TextSegNet's part IoU (``t2g_core.eval.segmentation``)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from t2g_core.cli.arg_types import category_list
from t2g_core.cli.output import write_json
from t2g_core.domain.name_lists import split_names


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "eval", help="tables 1 and 2 of the paper (PD, SIV, SD, diversity, part accuracy) on the test split",
        description="Evaluate the ground truth, the baselines, our model and its ablations on a built "
        "dataset's test (and unseen) objects. quick: a few objects, ~4 min on 2 cores, on data_cache/tiny "
        "(built there on first use, ~2 min); full: everything, on data_cache/default.",
    )
    p.add_argument("--data", default=None,
                   help="dataset folder (default: $T2G_DATA, else the preset's: quick data_cache/tiny, built "
                   "there when missing; full data_cache/default)")
    p.add_argument("--preset", choices=("quick", "full"), default="quick")
    p.add_argument("--checkpoints", default=None, help="checkpoint folder (default: $T2G_CHECKPOINT_DIR or shipped)")
    p.add_argument("--rows", default=None, help="comma-separated rows to compute (default: all of the preset's)")
    p.add_argument("--seed", type=int, default=0, help="seed of clouds, prompts and sampling")
    p.add_argument("--objects", type=int, default=None,
                   help="test objects (overrides the preset); with --segmentation: objects per category")
    p.add_argument("--unseen-objects", type=int, default=None, help="unseen objects (overrides the preset)")
    p.add_argument("--categories", type=category_list, default=None,
                   help="only these categories' objects, comma-separated (e.g. bottle,mug; default: all)")
    p.add_argument("--grasps", type=int, default=None, help="grasps per object (overrides the preset)")
    p.add_argument("--opt-iterations", type=int, default=None, help="optimisation iterations (default: the settings')")
    p.add_argument("--diffusion-steps", type=int, default=None, help="reverse diffusion steps (default: the settings')")
    p.add_argument("--guidance", type=float, default=None,
                   help="classifier-free guidance scale of the diffusion (default: the checkpoint's)")
    p.add_argument("--candidates-per-grasp", type=int, default=None,
                   help="grasps optimised per grasp returned (default: the settings preset's)")
    p.add_argument("--hold-check", action="store_true", default=None,
                   help="the model rows run the pipeline's hold check (each candidate simulated against "
                   "the cloud, those that hold ranked first)")
    p.add_argument("--no-top-up", dest="top_up", action="store_false", default=None,
                   help="the model rows make no second round of candidates when too few of the first touch the "
                   "named part (the pipeline before it)")
    p.add_argument("--dorsal-weight", type=float, default=None, metavar="W",
                   help="the model rows' optimiser keeps the back of the hand off the object with this weight "
                   "(default: the settings preset's, 0)")
    p.add_argument("--settings", default="fast",
                   help="pipeline settings presets of the model rows, comma-separated (fast, paper; default fast); "
                   "with several, each model row is computed per preset and named ROW@preset")
    p.add_argument("--hand", choices=("openhand", "mano"), default="openhand", help="hand model of the pipeline")
    p.add_argument("--mano-path", default=None, help="your MANO_RIGHT.pkl (for --hand mano)")
    p.add_argument("--json", default=None, help="write the result JSON here ('-' = stdout)")
    p.add_argument("--markdown", default=None, help="write the markdown tables here")
    p.add_argument("--picture", default=None,
                   help="PNG grid of grasps here (and a part-accuracy chart beside it, NAME_part_acc.png)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--skip", default=None, metavar="METRICS",
                   help="comma-separated metrics to leave out (sd, gripper: the two simulations, most of the time), "
                   "for quick tuning loops; their columns are null")
    seg = p.add_argument_group(
        "segmentation", "--segmentation evaluates TextSegNet alone instead of the tables: mean IoU of the named "
        "part with template prompts, held-out phrasings, partial and rotated clouds (uses --data, "
        "--checkpoints, --objects, --categories, --seed, --json, --markdown, --no-progress, --phrasings)")
    seg.add_argument("--segmentation", action="store_true", help="TextSegNet part IoU instead of the tables")
    seg.add_argument("--phrasings", type=int, default=1,
                     help="held-out phrasings per (object, part), each one sample (default 1; more: a steadier mean)")
    p.add_argument("--split", choices=("test", "val", "unseen"), default="test",
                   help="objects evaluated: test (default) or val (to choose settings on) for the tables' test "
                   "rows; with --segmentation test, val or unseen")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.segmentation:
        return run_segmentation(args)
    from t2g_core.eval import get_preset, markdown, parse_rows, run_eval
    from t2g_core.eval.data import preset_data_dir
    from t2g_core.eval.picture import render_pictures
    from t2g_core.pipeline.presets import parse_presets

    preset = get_preset(args.preset).with_overrides(
        max_objects=args.objects, max_unseen_objects=args.unseen_objects, categories=args.categories,
        grasps_per_object=args.grasps,
        opt_iterations=args.opt_iterations, diffusion_steps=args.diffusion_steps, guidance=args.guidance,
        candidates_per_grasp=args.candidates_per_grasp, hold_check=args.hold_check, top_up=args.top_up,
        dorsal_weight=args.dorsal_weight)
    data = preset_data_dir(preset, args.data, progress=not args.no_progress)
    result = run_eval(data, preset=preset, rows=parse_rows(args.rows), checkpoints=args.checkpoints,
                      seed=args.seed, hand=args.hand, mano_path=args.mano_path, progress=not args.no_progress,
                      split=args.split, settings=parse_presets(args.settings),
                      skip=split_names(args.skip))
    payload = result.to_json()
    if args.picture:
        payload["meta"]["pictures"] = [str(p) for p in render_pictures(result, args.picture)]
    info = _report(markdown(payload), payload, args)
    for path in payload["meta"].get("pictures", []):
        print(f"wrote picture {path}", file=info)
    return 0


def _report(text: str, payload: dict, args: argparse.Namespace):
    """Print the markdown, write it (``--markdown``) and the JSON (``--json``); the stream used for
    messages (stderr when the JSON goes to stdout, which then stays pure JSON)."""
    info = sys.stderr if args.json == "-" else sys.stdout
    print(text, file=info)
    if args.markdown:
        Path(args.markdown).parent.mkdir(parents=True, exist_ok=True)
        Path(args.markdown).write_text(text)
    write_json(payload, args.json)
    for what, path in (("JSON", args.json), ("markdown", args.markdown)):
        if path and path != "-":
            print(f"wrote {what} {path}", file=info)
    return info


def run_segmentation(args: argparse.Namespace) -> int:
    """``t2g eval --segmentation``: TextSegNet's part IoU per condition (JSON, markdown)."""
    import time

    import torch

    from t2g_core.data.dataset import SplitData, read_manifest
    from t2g_core.models.checkpoint import trained_on
    from t2g_core.eval.objects import resolve_data_dir
    from t2g_core.eval.segmentation import evaluate_segmentation, load_segnet, markdown

    start = time.perf_counter()
    data = resolve_data_dir(args.data)
    split = SplitData.load(data, args.split)
    model, text_encoder, ckpt = load_segnet(args.checkpoints)
    result = evaluate_segmentation(model, text_encoder, split, max_per_category=args.objects,
                                   categories=args.categories, seed=args.seed, phrasings=args.phrasings,
                                   progress=not args.no_progress)
    manifest = read_manifest(data)
    notes = {}
    if trained_on(ckpt, manifest) is False:
        notes["checkpoints"] = (f"the segnet was trained on another dataset than {data}: make sure its "
                                f"{args.split} objects were not in its training set")
    result["meta"] = {
        "data": {"dir": str(data), "hash": manifest.get("hash"), "preset": manifest.get("preset")},
        "checkpoint": {k: ckpt.get(k) for k in ("path", "dataset_hash", "dataset_build_key", "epoch", "metrics")},
        "max_per_category": args.objects,
        "categories": args.categories,
        "notes": notes,
        "wall_s": round(time.perf_counter() - start, 2),
        "torch_threads": torch.get_num_threads(),
    }
    _report(markdown(result), result, args)
    return 0
