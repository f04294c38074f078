"""``t2g demo``: the main job on the embedded default (the demo mug and its prompt), in-process."""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from t2g_core.cli.arg_types import int_at_least, seed
from t2g_core.cli.output import write_json


def register(sub) -> None:
    p = sub.add_parser("demo", help="grasp the handle of the embedded demo mug; writes pictures and prints where")
    p.add_argument("--prompt", default=None, help="another prompt for the demo mug (default: its handle)")
    p.add_argument("--num", type=int_at_least(1), default=20)
    p.add_argument("--seed", type=seed, default=0)
    p.add_argument("--out", default="out/demo")
    p.add_argument("--checkpoints", help="model folder (default: the shipped models)")
    p.add_argument("--json", help="write the result JSON here too ('-' = stdout)")
    p.set_defaults(func=run)


def run(args) -> int:
    from t2g_core.cli.synthesize import summary
    from t2g_core.data.examples import DEMO_PROMPT, demo_cloud
    from t2g_core.pipeline import Text2Grasp
    from t2g_core.viz.grasps import export_grasps_glb, render_grasps

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cloud = demo_cloud()
    np.save(out / "demo_cloud.npy", cloud)
    t0 = time.perf_counter()
    pipe = Text2Grasp.from_pretrained(args.checkpoints)
    load_s = time.perf_counter() - t0
    gs = pipe.synthesize(cloud, args.prompt or DEMO_PROMPT, args.num, seed=args.seed)
    png = render_grasps(gs, out / "grasps.png")
    glb = export_grasps_glb(gs, out / "grasps.glb")
    result = gs.to_dict()
    write_json(result, str(out / "grasps.json"))
    write_json(result, args.json)
    if args.json != "-":
        print(f"models loaded in {load_s:.1f} s")
        print(summary(gs))
        print(f"wrote {png} (picture), {glb} (3-D, open in any glTF viewer), {out / 'grasps.json'}, "
              f"{out / 'demo_cloud.npy'} (the input cloud)")
    return 0
