"""The built dataset follows the on-disk layout and the 66-d grasp layout of t2g_core.domain.schema."""
from __future__ import annotations

import numpy as np
import torch
import trimesh

from t2g_core.data.grasps.init import BETA_CLIP
from t2g_core.domain.npz_io import load_npz
from t2g_core.domain.schema import GRASP_DIM, NUM_SURFACE_POINTS, SLICES, SPLIT_ARRAYS, SPLITS
from t2g_core.hand.limits import LIMIT_TOLERANCE
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.metrics import fingers_in_contact


def _mesh(out, obj_id) -> PartMesh:
    m = load_npz(out / "meshes" / f"{obj_id}.npz")
    return PartMesh(m["vertices"], m["faces"], m["face_labels"], tuple(m["part_names"]), str(m["category"]))


def test_split_files_hold_the_schema_arrays(built):
    out, _ = built
    for split in SPLITS:
        d = load_npz(out / f"{split}.npz")
        assert set(d) == set(SPLIT_ARRAYS)
        o, g = len(d["obj_ids"]), len(d["g_vec"])
        assert d["obj_points"].shape == (o, NUM_SURFACE_POINTS, 3) and d["obj_points"].dtype == np.float32
        assert d["obj_normals"].shape == (o, NUM_SURFACE_POINTS, 3)
        assert d["obj_labels"].shape == (o, NUM_SURFACE_POINTS) and d["obj_labels"].dtype == np.int8
        assert d["obj_part_names"].shape[0] == o
        assert d["g_vec"].shape == (g, GRASP_DIM) and d["g_vec"].dtype == np.float32
        for key in ("g_obj", "g_part", "g_intended_part", "g_type", "g_hand"):
            assert d[key].shape == (g,)
        if g:
            assert d["g_obj"].min() >= 0 and d["g_obj"].max() < o
            assert set(d["g_hand"]) == {"openhand"}
    train = load_npz(out / "train.npz")
    assert len(train["obj_ids"]) == 1 and len(train["g_vec"]) > 0
    assert list(train["obj_part_names"][0]) == ["body", "handle"]


def test_objects_are_centred_and_meshes_match_the_points(built):
    out, _ = built
    d = load_npz(out / "train.npz")
    assert np.abs(d["obj_points"].mean(axis=1)).max() < 1e-4  # centred on the samples' centroid
    mesh = _mesh(out, d["obj_ids"][0])
    tm = mesh.to_trimesh()
    assert tm.is_watertight
    _, dist, face = trimesh.proximity.closest_point(tm, d["obj_points"][0][::16].astype(np.float64))
    assert dist.max() < 1e-4  # the points lie on the stored mesh, in the same frame
    assert np.array_equal(mesh.face_labels[face], d["obj_labels"][0][::16])


def test_grasp_vectors_have_the_66d_layout_and_plausible_ranges(built, hand):
    out, _ = built
    d = load_npz(out / "train.npz")
    vec = torch.as_tensor(d["g_vec"])
    pose, betas, transl, fingers = (vec[:, SLICES[k]] for k in ("pose", "betas", "transl", "fingers"))
    angles = hand.pose_to_anatomical(pose)
    assert bool((angles <= hand.limit_upper + LIMIT_TOLERANCE).all() and (angles >= hand.limit_lower - LIMIT_TOLERANCE).all())
    assert float(betas.abs().max()) <= BETA_CLIP + 1e-6
    assert float(transl.norm(dim=1).max()) < 0.3  # metres, object-centred frame
    assert set(np.unique(fingers.numpy())) <= {0.0, 1.0}
    with torch.no_grad():
        verts = hand(pose, betas, transl).vertices.numpy().astype(np.float64)
    tips = {k: v.numpy() for k, v in hand.tip_vertex_ids.items()}
    recomputed = fingers_in_contact(verts, tips, _mesh(out, d["obj_ids"][0]))
    assert np.array_equal(recomputed, fingers.numpy().astype(np.int64))
    assert (fingers.sum(1) >= 1).all()
