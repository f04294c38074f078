"""Gripper grasps on a built dataset's split (test by default): per part prompt, the share of returned hand grasps
that give a valid gripper grasp closing on the named part, and the share of those that hold the
object in the gripper simulation. Prints a markdown table per category and part (summed over the
split's objects), and how well the grasps' ``part_confidence`` tells the "ok" grasps that close on
the named part from those that do not; --json writes the per-object rows. Tune on ``--split
val``; measure test once.

    python scripts/gripper_acceptance.py --data data_cache/tiny --grasps 10 [--json out.json]

The named part is judged on the dataset's labelled surface points (the cloud point nearest to the
gripper's centre); the pipeline's own check used its segmenter's labels. Canonical object frame,
gravity -z, the object's realistic mass (``metrics.object_mass_kg``).
"""
from __future__ import annotations

import argparse
import json
import time
from collections import defaultdict

import numpy as np
from scipy.spatial import cKDTree

from t2g_core import metrics
from t2g_core.eval import requests
from t2g_core.eval.objects import load_objects, resolve_data_dir
from t2g_core.gripper import GripperConfig
from t2g_core.pipeline import Text2Grasp


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default="data_cache/tiny")
    ap.add_argument("--split", default="test")
    ap.add_argument("--grasps", type=int, default=10, help="grasps per part prompt")
    ap.add_argument("--objects", type=int, default=None)
    ap.add_argument("--categories", nargs="+", default=None, help="only these categories (default: all)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", default=None)
    ap.add_argument("--gripper-max-width", type=float, default=GripperConfig.max_width,
                    help=f"the gripper's widest opening, m (default {GripperConfig.max_width}, Franka-Hand-like)")
    args = ap.parse_args()
    gripper = GripperConfig(max_width=args.gripper_max_width)
    start = time.perf_counter()
    objects = load_objects(resolve_data_dir(args.data), args.split, args.objects, args.categories)
    pipe = Text2Grasp.from_pretrained()
    rows = []
    statuses: dict[str, int] = defaultdict(int)
    confidence: dict[bool, list[float]] = {True: [], False: []}  # of "ok" grasps, by closing on the part
    with metrics.ObjectCache() as cache:
        for obj in objects:
            view = requests.input_view(obj, "canonical", args.split, args.seed)
            tree = cKDTree(obj.points)
            for part, name in enumerate(obj.part_names):
                prompt = requests.prompt_for(obj, part, "template", args.seed, args.split)
                res = pipe.synthesize(view.points, prompt, args.grasps,
                                      requests.request_seed(obj, part, args.seed, args.split), gripper=gripper)
                grip = res.gripper
                for s in grip.status:
                    statuses[str(s)] += 1
                centres = np.where(np.isfinite(grip.poses[:, :3, 3]), grip.poses[:, :3, 3], 0.0)
                on_gt = obj.labels[tree.query(centres)[1]] == part
                valid = grip.valid & on_gt
                confidence[True].extend(grip.part_confidence[valid].tolist())
                confidence[False].extend(grip.part_confidence[grip.valid & ~on_gt].tolist())
                held = np.zeros(len(grip), dtype=bool)
                if valid.any():
                    held[valid] = metrics.gripper_hold(grip.poses[valid], grip.widths[valid], obj.mesh,
                                                       config=gripper, cache=cache)
                rows.append({"object": obj.obj_id, "category": obj.category, "part": name, "grasps": len(res),
                             "valid_on_part": int(valid.sum()), "held": int(held.sum()),
                             "mass_kg": round(metrics.object_mass_kg(obj.mesh, cache=cache), 3)})
                print(f"{obj.obj_id} {name}: {valid.sum()}/{len(res)} valid on part, {held.sum()} held "
                      f"({', '.join(str(s) for s in grip.status)})", flush=True)
    print()
    groups: dict[tuple[str, str], list[dict]] = defaultdict(list)
    for r in rows:
        groups[(r["category"], r["part"])].append(r)
    print("| category | part | objects | grasps | valid on part (%) | held of those (%) | mass (kg) |")
    print("|---|---|---:|---:|---:|---:|---|")
    for (category, part), rs in groups.items():
        n, v, h = (sum(r[k] for r in rs) for k in ("grasps", "valid_on_part", "held"))
        masses = [r["mass_kg"] for r in rs]
        held = f"{100.0 * h / v:.0f}" if v else "-"
        print(f"| {category} | {part} | {len(rs)} | {n} | {100.0 * v / n:.0f} | {held} | "
              f"{min(masses):g}-{max(masses):g} |")
    total = {k: sum(r[k] for r in rows) for k in ("grasps", "valid_on_part", "held")}
    print(f"\nall: {total['valid_on_part']}/{total['grasps']} valid on part, {total['held']} held; statuses "
          f"{dict(statuses)}; {time.perf_counter() - start:.0f} s")
    right, wrong = (np.asarray(confidence[k]) for k in (True, False))
    print(f"\n'ok' grasps closing on the named part: {len(right)} (part_confidence median "
          f"{np.median(right) if len(right) else float('nan'):.2f}), elsewhere: {len(wrong)} (median "
          f"{np.median(wrong) if len(wrong) else float('nan'):.2f})")
    refusal = {}
    for t in (0.5, 0.6, 0.7, 0.8):
        refusal[t] = {"kept_right": float((right >= t).mean()) if len(right) else None,
                      "refused_wrong": float((wrong < t).mean()) if len(wrong) else None}
        print(f"refusing part_confidence < {t}: keeps {100 * (refusal[t]['kept_right'] or 0):.1f} % of those on "
              f"the part, refuses {100 * (refusal[t]['refused_wrong'] or 0):.1f} % of the others")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"rows": rows, "statuses": statuses, "total": total,
                       "confidence": {"right": right.tolist(), "wrong": wrong.tolist(),
                                      "refusal": {str(t): v for t, v in refusal.items()}}}, fh, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
