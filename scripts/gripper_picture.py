"""docs/gripper.png: the demo mug's best hand grasps with their parallel-jaw gripper grasps.

    python scripts/gripper_picture.py [--out docs/gripper.png] [--prompt TEXT] [--seed 0] [--num 20] [--show 3]

Runs the pipeline on the embedded demo cloud (with the demo's prompt unless ``--prompt`` names another) and draws the ``--show`` best-ranked hand grasps with
their gripper grasps (a cell names the reason where a hand grasp gives no valid gripper grasp).
"""
from __future__ import annotations

import argparse
import numpy as np


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs/gripper.png")
    ap.add_argument("--prompt", default=None, help="default: the demo's prompt")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--num", type=int, default=20)
    ap.add_argument("--show", type=int, default=3)
    args = ap.parse_args()
    from t2g_core.data.examples import DEMO_PROMPT, demo_cloud
    from t2g_core.pipeline import Text2Grasp
    from t2g_core.viz.grasps import render_grasps

    res = Text2Grasp.from_pretrained().synthesize(demo_cloud(), args.prompt or DEMO_PROMPT, args.num, seed=args.seed)
    out = render_grasps(res, args.out, top=args.show, gripper=True, cell=420)
    print(f"wrote {out}; gripper statuses of the {args.num} grasps "
          f"{dict(zip(*np.unique(res.gripper.status.astype(str), return_counts=True)))}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
