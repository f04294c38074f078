"""A tiny synthetic dataset in the layout of ``t2g_core.domain.schema`` (built in well under a second).

Objects are boxes elongated along x whose two halves are two parts of a
category (x < 0: first part, x >= 0: second part). Each grasp sits near the
centre of its part, with a part-specific pose, so a model can learn the link.
"""
from __future__ import annotations

import json

import numpy as np
import pytest

from t2g_core.domain.npz_io import save_npz, sha256_files

CATEGORIES = (("mug", ("body", "handle")), ("knife", ("blade", "handle")))
TINY_OVERRIDES = (
    "condition.num_points=128",
    "condition.dim=32",
    "condition.point.sa1_centroids=32",
    "condition.point.sa1_k=8",
    "condition.point.sa1_radius=0.05",
    "condition.point.sa1_widths=16,32",
    "condition.point.sa2_centroids=8",
    "condition.point.sa2_k=8",
    "condition.point.sa2_radius=0.1",
    "condition.point.sa2_widths=32,32",
    "condition.point.fp_widths=32,32",
    "condition.fusion.heads=2",
)
MODEL_OVERRIDES = {
    "diffusion": TINY_OVERRIDES + ("denoiser.dim=32", "denoiser.layers=1", "denoiser.num_tokens=2", "denoiser.heads=2"),
    "vae": TINY_OVERRIDES + ("encoder.dim=32", "encoder.layers=1", "encoder.num_tokens=2", "encoder.heads=2",
                             "decoder.dim=32", "decoder.layers=1", "decoder.num_tokens=2", "decoder.heads=2"),
    # The toy parts are mirror images told apart only by the sign of x, which the canonical
    # frame does not keep; the tests of the canonical frame are in tests/models.
    "segnet": TINY_OVERRIDES + ("head_width=16", "canonical_frame=false"),
}


def box_surface(rng, size, n):
    """n points (n, 3) and outward normals uniformly on an axis-aligned box centred at 0."""
    half = np.asarray(size) / 2.0
    areas = np.array([size[1] * size[2], size[0] * size[2], size[0] * size[1]]).repeat(2)
    face = rng.choice(6, size=n, p=areas / areas.sum())
    axis, sign = face // 2, np.where(face % 2 == 0, -1.0, 1.0)
    pts = rng.uniform(-half, half, size=(n, 3))
    pts[np.arange(n), axis] = sign * half[axis]
    normals = np.zeros((n, 3))
    normals[np.arange(n), axis] = sign
    return pts, normals


def make_split(rng, num_objects, grasps_per_part, points=512):
    arrays = {k: [] for k in ("obj_ids", "obj_category", "obj_part_names", "obj_points", "obj_normals", "obj_labels")}
    g = {k: [] for k in ("g_obj", "g_vec", "g_part", "g_intended_part", "g_type", "g_hand")}
    for o in range(num_objects):
        cat, parts = CATEGORIES[o % len(CATEGORIES)]
        size = np.array([rng.uniform(0.12, 0.2), rng.uniform(0.03, 0.06), rng.uniform(0.03, 0.06)])
        pts, nrm = box_surface(rng, size, points)
        pts -= pts.mean(0)
        labels = (pts[:, 0] >= 0).astype(np.int8)
        arrays["obj_ids"].append(f"{cat}_{o:03d}")
        arrays["obj_category"].append(cat)
        arrays["obj_part_names"].append(list(parts))
        arrays["obj_points"].append(pts.astype(np.float32))
        arrays["obj_normals"].append(nrm.astype(np.float32))
        arrays["obj_labels"].append(labels)
        for p in range(2):
            centre = pts[labels == p].mean(0)
            for _ in range(grasps_per_part):
                vec = np.zeros(66)
                vec[:3] = [0.0, np.pi / 2 if p else -np.pi / 2, 0.0] + rng.normal(0, 0.1, 3)
                vec[3:48] = rng.normal(0.3 * (p + 1), 0.05, 45)
                vec[48:58] = rng.normal(0, 0.5, 10)
                vec[58:61] = centre + rng.normal(0, 0.01, 3) + [0, 0, 0.05]
                vec[61:66] = [1, 1, 1, p, p]
                g["g_obj"].append(o)
                g["g_vec"].append(vec.astype(np.float32))
                g["g_part"].append(p)
                g["g_intended_part"].append(p)
                g["g_type"].append("power")
                g["g_hand"].append("openhand")
    out = {k: np.asarray(v) for k, v in arrays.items()}
    out.update({
        "g_obj": np.asarray(g["g_obj"], np.int32), "g_vec": np.stack(g["g_vec"]),
        "g_part": np.asarray(g["g_part"], np.int8), "g_intended_part": np.asarray(g["g_intended_part"], np.int8),
        "g_type": np.asarray(g["g_type"]), "g_hand": np.asarray(g["g_hand"]),
    })
    return out


def write_dataset(folder, seed=0, train_objects=4, val_objects=2, grasps_per_part=6):
    rng = np.random.default_rng(seed)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for split, n in (("train", train_objects), ("val", val_objects)):
        save_npz(folder / f"{split}.npz", make_split(rng, n, grasps_per_part))
        paths.append(folder / f"{split}.npz")
    (folder / "manifest.json").write_text(json.dumps({"preset": "test", "seed": seed, "hash": sha256_files(paths),
                                                       "build_key": f"test-{seed}"}))
    return folder


@pytest.fixture(scope="session")
def tiny_data(tmp_path_factory):
    return write_dataset(tmp_path_factory.mktemp("tiny_data"))


@pytest.fixture(scope="session")
def model_overrides():
    return MODEL_OVERRIDES
