"""``t2g synthesize`` and ``t2g segment``: grasps / a part mask for a mesh or a cloud file."""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from t2g_core.cli.arg_types import int_at_least, seed
from t2g_core.cli.output import write_json

MESH_SAMPLES = 4096
UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}  # metres per unit of an input file
DORSAL_HELP = ("weight of the optimiser's term keeping the back of the hand and the knuckles off the object "
               "(default 0: off; on val 30 made 81 %% of the grasps touch with the palm and finger pads instead "
               "of 68 %%, with 27 %% less penetration and 12 %% more simulation displacement)")


def add_input_args(p: argparse.ArgumentParser) -> None:
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--mesh", help="object mesh (.obj .ply .stl .glb), metres unless --units says otherwise")
    src.add_argument("--points", help="point cloud (.npy (N,3) or .ply), metres unless --units says otherwise")
    p.add_argument("--units", choices=tuple(UNITS), default="m",
                   help="length unit of the --mesh or --points file (default m); it is scaled to metres, and "
                   "every result is in metres")
    p.add_argument("--prompt", required=True, help='e.g. "grasp the handle of the mug"')
    p.add_argument("--category", help="object category when the prompt does not name it")
    p.add_argument("--seed", type=seed, default=None, help="random seed, >= 0 (default: a new random one)")
    p.add_argument("--out", default="out", help="folder for pictures and files (default: out)")
    p.add_argument("--json", help="write the result as JSON here ('-' = stdout)")
    p.add_argument("--checkpoints", help="model folder (default: the shipped models)")
    p.add_argument("--hand", default="openhand", choices=("openhand", "mano"))
    p.add_argument("--mano-path", help="your MANO_RIGHT.pkl (with --hand mano)")
    p.add_argument("--device", default="cpu", help="cpu, cuda or cuda:N (default cpu)")
    p.add_argument("--preset", choices=("fast", "paper"), default="fast",
                   help="sampler and optimiser settings: fast (default; few DDIM steps, optimisation that stops "
                   "when converged) or paper (DDPM over T = 100 steps, 200 iterations)")


def load_input(args) -> np.ndarray:
    """(N, 3) points in metres from --mesh (surface samples) or --points, in the file's frame scaled
    from ``--units``; first an InputError when ``--out`` is a file or the prompt is no usable text,
    before any work is done (the models take seconds to load)."""
    from t2g_core.errors import InputError
    from t2g_core.geometry.mesh_io import load_mesh, load_points
    from t2g_core.geometry.outer_surface import outer_surface
    from t2g_core.geometry.sampling import sample_surface
    from t2g_core.geometry.validate import UnitError, check_points
    from t2g_core.text import check_text

    if Path(args.out).exists() and not Path(args.out).is_dir():
        raise InputError(f"--out {args.out} is a file; give a folder for the results")
    check_text(args.prompt)
    if args.mesh:
        mesh = outer_surface(load_mesh(args.mesh))  # no samples on faces buried inside other pieces
        points = sample_surface(mesh, MESH_SAMPLES, seed=0 if args.seed is None else args.seed).points
    else:
        points = load_points(args.points)
    points = points if args.units == "m" else np.asarray(points, dtype=np.float64) * UNITS[args.units]
    try:
        check_points(points)  # before the models load: a unit error is the usual first mistake
    except UnitError as exc:
        raise InputError(f"{exc} (here: --units {exc.unit})") from None
    return points


def load_pipeline(args):
    from t2g_core.pipeline import Text2Grasp

    return Text2Grasp.from_pretrained(args.checkpoints, hand=args.hand, mano_path=args.mano_path, device=args.device,
                                      preset=args.preset)


def register(sub) -> None:
    p = sub.add_parser("synthesize", help="grasps for a mesh or point cloud and a prompt naming the part")
    add_input_args(p)
    p.add_argument("--num", type=int_at_least(1), default=20, help="number of grasps (default 20)")
    p.add_argument("--guidance", type=float, default=None,
                   help="classifier-free guidance scale of the diffusion, 1 = none (default: the checkpoint's)")
    p.add_argument("--top", type=int_at_least(1), default=4, help="grasps drawn in the picture and the GLB")
    p.add_argument("--gripper", action="store_true",
                   help="also draw each grasp's parallel-jaw gripper grasp in the picture and the GLB")
    p.add_argument("--gripper-max-width", type=float, default=None, metavar="M",
                   help="the gripper's widest opening in metres (default: the Franka-Hand-like 0.08)")
    p.add_argument("--hold-check", action="store_true",
                   help="simulate each candidate holding the object against gravity (about 20 ms each) and rank "
                   "the ones that hold first; the result's scores get hold_cm")
    p.add_argument("--gravity", type=float, nargs=3, default=None, metavar=("X", "Y", "Z"),
                   help="direction of gravity in the input's frame, for --hold-check (default: the pipeline "
                   "config's, 0 0 -1)")
    p.add_argument("--no-top-up", dest="top_up", action="store_false",
                   help="no second round of candidates when too few of the first touch the named part (faster "
                   "on small parts, fewer grasps on them)")
    p.add_argument("--dorsal-weight", type=float, default=None, metavar="W", help=DORSAL_HELP)
    p.add_argument("--candidates-per-grasp", type=int, default=None, metavar="N",
                   help="grasps optimised and scored per grasp returned, the best kept (1-8; default: the "
                   "settings preset's, 2); 4 with --hold-check holds best")
    p.set_defaults(func=run_synthesize)
    s = sub.add_parser("segment", help="the part a prompt names, as a per-point mask (TextSegNet)")
    add_input_args(s)
    s.set_defaults(func=run_segment)


def run_synthesize(args) -> int:
    from t2g_core.gripper import GripperConfig
    from t2g_core.models.diffusion.sampler import check_guidance
    from t2g_core.pipeline.text2grasp import check_candidates_per_grasp, check_dorsal_weight
    from t2g_core.viz.grasps import export_grasps_glb, render_grasps

    if args.guidance is not None:
        check_guidance(args.guidance)  # before the files and the models load
    if args.dorsal_weight is not None:
        check_dorsal_weight(args.dorsal_weight)
    if args.candidates_per_grasp is not None:
        check_candidates_per_grasp(args.candidates_per_grasp)
    gripper = None if args.gripper_max_width is None else GripperConfig(max_width=args.gripper_max_width)
    points = load_input(args)
    gs = load_pipeline(args).synthesize(points, args.prompt, args.num, seed=args.seed, category=args.category,
                                          guidance=args.guidance, gripper=gripper, hold_check=args.hold_check,
                                          gravity=args.gravity, top_up=args.top_up,
                                          dorsal_weight=args.dorsal_weight,
                                          candidates_per_grasp=args.candidates_per_grasp)
    out = Path(args.out)
    png = render_grasps(gs, out / "grasps.png", top=args.top, gripper=args.gripper)
    glb = export_grasps_glb(gs, out / "grasps.glb", top=args.top, gripper=args.gripper)
    result = gs.to_dict()
    write_json(result, str(out / "grasps.json"))
    write_json(result, args.json)
    if args.json != "-":
        print(summary(gs))
        print(f"wrote {png}, {glb} and {out / 'grasps.json'}")
    return 0


def summary(gs) -> str:
    """A few lines a person reads: what was asked, what came out, how long it took."""
    from t2g_core.metrics.summary import PALMAR_MIN
    from t2g_core.pipeline.hold_check import HOLD_LIMIT_CM

    on_part = float(np.mean(np.asarray(gs.scores["contact_part"]) == gs.part)) * 100.0
    palmar = "" if "palmar_share" not in gs.scores else \
        (f"; {float(np.mean(np.nan_to_num(gs.scores['palmar_share'], nan=0.0) >= PALMAR_MIN)) * 100.0:.0f} % "
         f"touch with the palm and finger pads")
    t = gs.timings
    stages = ", ".join(f"{k} {v:.2f}" for k, v in t.items() if k != "total")
    held = "" if "hold_cm" not in gs.scores else \
        f"; {int(np.sum(gs.scores['hold_cm'] <= HOLD_LIMIT_CM))} hold the object (moved <= {HOLD_LIMIT_CM:g} cm)"
    return (f"{len(gs)} grasps for {gs.prompt!r}: part {gs.part!r} of {gs.category or 'an unnamed object'}; "
            f"{on_part:.0f} % touch it most{palmar}; best penetration {gs.scores['penetration_cm'][0]:.2f} cm{held}\n"
            f"time {t.get('total', 0.0):.2f} s ({stages})")


def run_segment(args) -> int:
    from t2g_core.viz import palette
    from t2g_core.viz.render import render_meshes

    points = load_input(args)
    seg = load_pipeline(args).segment(points, args.prompt, category=args.category, seed=args.seed)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    # one entry per row of the input (False where a row is NaN or infinite); a mesh's input is
    # its surface samples, written beside the mask
    mask = np.zeros(len(points), dtype=bool)
    mask[np.isfinite(points).all(axis=1)] = seg.mask
    np.save(out / "mask.npy", mask)
    files = {"mask_file": str(out / "mask.npy")}
    if args.mesh:
        np.save(out / "points.npy", np.asarray(points, dtype=np.float64))
        files["points_file"] = str(out / "points.npy")
    colours = np.where(seg.mask[:, None], np.array(palette.HIGHLIGHT), np.array(palette.OBJECT))
    png = render_meshes([], out / "segment.png", points=[(seg.points, colours)],
                        title=f"{args.prompt!r}: {seg.part} in red ({int(seg.mask.sum())} of {len(seg.mask)} points)")
    result = {"prompt": seg.prompt, "part": seg.part, "category": seg.category, "num_points": int(len(seg.mask)),
              "num_on_part": int(seg.mask.sum()), "fraction_on_part": float(seg.mask.mean()),
              **files, "picture": str(png)}
    write_json(result, args.json)
    if args.json != "-":
        print(f"{result['num_on_part']} of {result['num_points']} points on the {seg.part}; wrote {png} and "
              + " and ".join(v for k, v in files.items()))
    return 0
