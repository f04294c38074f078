"""Transfer to shapes the procedural objects lack: hand-built objects of trimesh primitives.

The procedural val and test objects share their generators' blind spots, so a
score on them says little about a user's mesh. These objects are built by hand
from cylinders, boxes, cones and tori (metres, part-labelled, never trained
on), sampled as a 20,000-point cloud in a random camera pose 0.5-1 m away, and
given to the pipeline with the template prompt of every part. Printed per
object and part: the share of grasps whose contacts lie most on the named part
(the contact labeller of ``t2g eval``, on the true parts) and the segmenter's
IoU of that part on the cloud.

    .venv/bin/python scripts/primitive_transfer.py [--grasps 10] [--seeds 2] [--json out.json]
"""
from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation

from t2g_core import Text2Grasp
from t2g_core.domain.taxonomy import template_prompt
from t2g_core.geometry.outer_surface import outer_surface
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.metrics import contact_part_labels

CLOUD_POINTS = 20_000


def _cylinder(radius: float, height: float, z0: float) -> trimesh.Trimesh:
    """An upright cylinder from z0 to z0 + height."""
    return trimesh.creation.cylinder(radius=radius, height=height, sections=48,
                                     transform=trimesh.transformations.translation_matrix([0, 0, z0 + height / 2]))


def _box(size, centre) -> trimesh.Trimesh:
    return trimesh.creation.box(size, transform=trimesh.transformations.translation_matrix(centre))


def _ring_handle(major: float, minor: float, x: float, z: float) -> trimesh.Trimesh:
    """A torus in the x-z plane centred at (x, 0, z): a mug's loop handle."""
    ring = trimesh.creation.torus(major_radius=major, minor_radius=minor, major_sections=48, minor_sections=16)
    ring.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0]))
    ring.apply_translation([x, 0, z])
    return ring


def _bowl(radius: float, depth: float, rim_z: float) -> trimesh.Trimesh:
    """A cone opening upwards, its rim at ``rim_z`` and its tip ``depth`` below: a wine glass's bowl."""
    cone = trimesh.creation.cone(radius=radius, height=depth, sections=48)
    cone.apply_transform(trimesh.transformations.rotation_matrix(np.pi, [1, 0, 0]))
    cone.apply_translation([0, 0, rim_z])
    return cone


def _horizontal(mesh: trimesh.Trimesh, x0: float) -> trimesh.Trimesh:
    """``mesh`` (built along +z from 0) laid along +x, starting at x = x0."""
    mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    mesh.apply_translation([x0, 0, 0])
    return mesh


def objects() -> dict[str, PartMesh]:
    """Name -> part-labelled mesh (metres, object frame), parts in the taxonomy's names."""
    made = {
        "mug": ("mug", {"body": _cylinder(0.04, 0.09, 0.0), "handle": _ring_handle(0.025, 0.006, 0.055, 0.045)}),
        "mug_tall": ("mug", {"body": _cylinder(0.035, 0.12, 0.0), "handle": _ring_handle(0.03, 0.007, 0.05, 0.06)}),
        "bottle": ("bottle", {"body": _cylinder(0.03, 0.15, 0.0), "neck": _cylinder(0.015, 0.03, 0.15),
                              "cap": _cylinder(0.017, 0.02, 0.18)}),
        "knife": ("knife", {"handle": _box([0.10, 0.02, 0.012], [0.05, 0, 0]),
                            "blade": _box([0.12, 0.03, 0.002], [0.16, 0, 0])}),
        "hammer": ("hammer", {"handle": _horizontal(_cylinder(0.013, 0.25, 0.0), 0.0),
                              "head": _box([0.03, 0.10, 0.03], [0.265, 0, 0])}),
        "screwdriver": ("screwdriver", {"handle": _horizontal(_cylinder(0.015, 0.10, 0.0), 0.0),
                                        "shaft": _horizontal(_cylinder(0.003, 0.10, 0.0), 0.10)}),
        "wine_glass": ("wine_glass", {
            "base": _cylinder(0.035, 0.004, 0.0), "stem": _cylinder(0.004, 0.09, 0.004),
            "bowl": _bowl(0.04, 0.082, 0.174)}),  # its tip 2 mm into the stem: one solid
        "frying_pan": ("frying_pan", {"pan": _cylinder(0.12, 0.04, 0.0),
                                      "handle": _box([0.18, 0.03, 0.012], [0.205, 0, 0.03])}),  # 5 mm into the pan
        "flashlight": ("flashlight", {"body": _horizontal(_cylinder(0.014, 0.14, 0.0), 0.0),
                                      "head": _horizontal(_cylinder(0.022, 0.05, 0.0), 0.14)}),
    }
    out = {}
    for name, (category, parts) in made.items():
        meshes = list(parts.values())
        labels = np.concatenate([np.full(len(m.faces), i) for i, m in enumerate(meshes)])
        whole = trimesh.util.concatenate(meshes)
        # one solid: a scan sees only the outer surface, not the discs where the parts meet inside it
        out[name] = outer_surface(PartMesh(np.asarray(whole.vertices, dtype=np.float64),
                                           np.asarray(whole.faces, dtype=np.int64), labels.astype(np.int64),
                                           tuple(parts), category))
    return out


@dataclass
class Cloud:
    """A scan of ``mesh``: points (N, 3) m in a camera frame, their true part labels, and the pose
    (rotation, translation) taking object coordinates into that frame."""

    points: np.ndarray
    labels: np.ndarray
    rotation: np.ndarray
    translation: np.ndarray


def scan(mesh: PartMesh, seed: int) -> Cloud:
    """``CLOUD_POINTS`` surface samples of ``mesh`` under a random rotation, 0.5-1 m from the origin."""
    rng = np.random.default_rng(seed)
    points, faces = trimesh.sample.sample_surface(mesh.to_trimesh(), CLOUD_POINTS, seed=int(rng.integers(2**31)))
    rot = Rotation.random(random_state=int(rng.integers(2**31))).as_matrix()
    shift = rng.normal(size=3)
    shift *= rng.uniform(0.5, 1.0) / np.linalg.norm(shift)
    return Cloud(points @ rot.T + shift, mesh.face_labels[faces], rot, shift)


def measure(pipe: Text2Grasp, grasps: int, seeds: int) -> list[dict]:
    """One row per (object, part): on-part share of the grasps (%) and segmenter IoU, over ``seeds`` scans."""
    rows = []
    for name, mesh in objects().items():
        for part_index, part in enumerate(mesh.part_names):
            prompt = template_prompt(mesh.category, part)
            on, ious = [], []
            for seed in range(seeds):
                cloud = scan(mesh, seed)
                res = pipe.synthesize(cloud.points, prompt, grasps, seed=seed)
                hands = (res.vertices - cloud.translation) @ cloud.rotation  # back to the object frame
                held = contact_part_labels(hands, res.faces, mesh)
                on.append(np.mean(held == part_index))
                mask = pipe.segment(cloud.points, prompt, seed=seed).mask
                truth = cloud.labels == part_index
                ious.append((mask & truth).sum() / max((mask | truth).sum(), 1))
            rows.append({"object": name, "category": mesh.category, "part": part,
                         "on_part_pct": 100.0 * float(np.mean(on)), "segmenter_iou": float(np.mean(ious))})
            print(f"{name:12s} {part:9s} on part {rows[-1]['on_part_pct']:5.1f} %   segmenter IoU "
                  f"{rows[-1]['segmenter_iou']:.2f}", flush=True)
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--grasps", type=int, default=10, help="grasps per prompt and scan")
    ap.add_argument("--seeds", type=int, default=2, help="scans (poses and samples) per object")
    ap.add_argument("--json", help="also write the rows here")
    args = ap.parse_args(argv)
    rows = measure(Text2Grasp.from_pretrained(), args.grasps, args.seeds)
    mean = float(np.mean([r["on_part_pct"] for r in rows]))
    print(f"mean over {len(rows)} parts: {mean:.1f} % of grasps on the named part")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"rows": rows, "mean_on_part_pct": mean, "grasps": args.grasps, "seeds": args.seeds}, f,
                      indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
