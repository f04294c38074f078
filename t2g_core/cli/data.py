"""``t2g data build|bank|show|stats``: build the ground-truth dataset (or restore it from a grasp bank);
bank it; picture its grasps; its statistics."""
from __future__ import annotations

import argparse

from t2g_core.cli.output import write_json


def register(subparsers: argparse._SubParsersAction) -> None:
    from t2g_core.data.presets import PRESETS

    parser = subparsers.add_parser("data", help="build the ground-truth grasp dataset or picture it")
    sub = parser.add_subparsers(dest="data_command", metavar="ACTION")
    sub.required = True

    build = sub.add_parser("build", help="procedural objects + synthesised grasps -> DIR (resumable)")
    build.add_argument("--preset", choices=tuple(PRESETS), default="tiny",
                       help="tiny: 4 categories, ~2 min; default: the training set, 12 categories (~1.5-2 h on 2 "
                            "idle cores); objects, val-objects: objects only (TextSegNet; a larger val set)")
    build.add_argument("--out", required=True, help="dataset folder (a rerun resumes it)")
    build.add_argument("--workers", type=int, default=2, help="worker processes (0 or 1: in this process)")
    build.add_argument("--seed", type=int, default=0, help="random seed of the whole build")
    build.add_argument("--executor", choices=("local", "ray"), default="local",
                       help="local worker processes, or Ray tasks (optional extra; same shards for a seed)")
    build.add_argument("--address", default=None,
                       help="Ray cluster to join with --executor ray ('auto', 'ray://HOST:10001'); "
                            "default: a local Ray instance with --workers CPUs")
    build.add_argument("--hand", choices=("openhand", "mano"), default="openhand", help="hand model")
    build.add_argument("--mano-path", default=None, help="your MANO_RIGHT.pkl (for --hand mano)")
    build.add_argument("--json", default=None, help="also write the manifest here ('-' = stdout)")
    build.add_argument("--bank", default=None,
                       help="restore the objects this grasp bank holds instead of synthesising them "
                            "(default: the bank shipped for the preset, when there is one)")
    build.add_argument("--from-scratch", action="store_true", help="synthesise every object; ignore any bank")
    build.set_defaults(func=_build)

    bank = sub.add_parser("bank", help="write the grasp bank of a (possibly partial) build: grasps and seeds")
    bank.add_argument("data", help="dataset folder (its shards)")
    bank.add_argument("--out", required=True, help="bank file to write (.npz)")
    bank.add_argument("--preset", default=None,
                      help="the build's preset, for a build without manifest.json yet (running or interrupted)")
    bank.add_argument("--seed", type=int, default=0, help="with --preset: the build's seed")
    bank.add_argument("--hand", default="openhand", help="with --preset: the build's hand model")
    bank.set_defaults(func=_bank)

    show = sub.add_parser("show", help="PNG grid of ground-truth grasps: categories (rows) x parts (columns)")
    show.add_argument("data", help="dataset folder")
    show.add_argument("--out", required=True, help="PNG file to write")
    show.add_argument("--split", default="train", help="split to show (default train)")
    show.add_argument("--per-part", type=int, default=2, help="grasps shown per part (default 2)")
    show.add_argument("--mano-path", default=None, help="your MANO_RIGHT.pkl (datasets built with MANO)")
    show.set_defaults(func=_show)

    stats = sub.add_parser("stats", help="objects, grasps, per-part counts and quality medians of a built dataset")
    stats.add_argument("data", help="dataset folder")
    stats.add_argument("--quota", type=int, default=None,
                       help="grasps wanted per (object, part) (default: the build's grasps_per_part)")
    stats.add_argument("--json", default=None, help="write the statistics as JSON here ('-' = stdout, no table)")
    stats.set_defaults(func=_stats)


def _build(args: argparse.Namespace) -> int:
    from t2g_core.data.bank import shipped_bank
    from t2g_core.data.build import build_dataset
    from t2g_core.data.presets import get_preset
    from t2g_core.errors import InputError

    if args.from_scratch and args.bank:
        raise InputError("--bank and --from-scratch exclude each other")
    bank = None if args.from_scratch else (args.bank or shipped_bank(args.preset))
    if bank and not args.bank and (args.seed != 0 or args.hand != "openhand"):
        bank = None  # shipped banks are seed 0 with the open hand
    manifest = build_dataset(get_preset(args.preset), args.out, workers=args.workers, seed=args.seed,
                             hand=args.hand, mano_path=args.mano_path, executor=args.executor,
                             address=args.address, bank=bank)
    q = manifest["quality"]
    print(f"wrote {args.out}: {sum(c['grasps'] for c in manifest['counts'].values())} grasps, "
          f"median PD {q['pd_cm_median']} cm, median SD {q['sd_cm_median']} cm, "
          f"acceptance {q['acceptance_rate_pct']} %, hash {manifest['hash'][:12]}")
    restored = manifest["timing"]["objects_restored_from_bank"]
    if restored:
        print(f"restored {restored} objects from the grasp bank {bank} (--from-scratch to synthesise them)")
    write_json(manifest, args.json)
    return 0


def _bank(args: argparse.Namespace) -> int:
    from t2g_core.data.bank import export_bank
    from t2g_core.data.presets import get_preset

    preset = get_preset(args.preset) if args.preset else None
    info = export_bank(args.data, args.out, preset, seed=args.seed, hand=args.hand)
    print(f"wrote {info['bank']}: {info['objects']} objects, {info['grasps']} grasps, {info['bytes'] / 1e6:.2f} MB")
    return 0


def _show(args: argparse.Namespace) -> int:
    from t2g_core.data.preview import render_dataset

    path = render_dataset(args.data, args.out, split=args.split, per_part=args.per_part, mano_path=args.mano_path)
    print(f"wrote {path}")
    return 0


def _stats(args: argparse.Namespace) -> int:
    from t2g_core.data.stats import dataset_stats, format_stats

    stats = dataset_stats(args.data, args.quota)
    if args.json != "-":
        print(format_stats(stats))
    write_json(stats, args.json)
    return 0
