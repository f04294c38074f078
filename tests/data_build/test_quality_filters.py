"""Kept grasps meet the quality limits, and the filters reject bad hands."""
from __future__ import annotations

import numpy as np
import torch
import trimesh

from t2g_core.data.grasps.filters import TOUCH_M, FilterLimits, finger_mask, judge, palmar_share
from t2g_core.metrics.mass import MASS_RANGE_KG, object_mass_kg
from t2g_core.data.grasps.scene import hand_kit
from t2g_core.data.grasps.types import GRASP_TYPES
from t2g_core.errors import InputError
from t2g_core.hand.regions import palm_normal
from t2g_core.domain.npz_io import load_npz
from t2g_core.domain.schema import SLICES
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.geometry.sampling import sample_surface
from t2g_core.metrics import (
    ObjectCache,
    contact_part_labels,
    penetration_depth_cm,
    simulation_displacement_cm,
    vertices_in_contact,
)
import pytest


def _data(out, split="train"):
    d = load_npz(out / f"{split}.npz")
    m = load_npz(out / "meshes" / f"{d['obj_ids'][0]}.npz")
    mesh = PartMesh(m["vertices"], m["faces"], m["face_labels"], tuple(m["part_names"]), str(m["category"]))
    return d, mesh


def _verts(hand, vec: np.ndarray) -> np.ndarray:
    v = torch.as_tensor(vec)
    with torch.no_grad():
        out = hand(v[:, SLICES["pose"]], v[:, SLICES["betas"]], v[:, SLICES["transl"]])
    return out.vertices.numpy().astype(np.float64)


def test_kept_grasps_are_shallow_and_labelled_with_their_intended_part(built, hand):
    out, _ = built
    for split in ("train", "val"):
        d, mesh = _data(out, split)
        verts = _verts(hand, d["g_vec"])
        assert penetration_depth_cm(verts, mesh).max() <= FilterLimits().max_pd_cm
        labels = contact_part_labels(verts, hand.faces_np, mesh, d["obj_points"][0], d["obj_labels"][0])
        assert np.array_equal(labels, d["g_part"]) and np.array_equal(labels, d["g_intended_part"])


def _judge(hand, hands, mesh, part, t, points, normals, labels):
    n = len(hands)
    with ObjectCache() as cache:
        return judge(hands, hand.faces_np, {k: x.numpy() for k, x in hand.tip_vertex_ids.items()}, mesh,
                     np.full(n, part), np.stack([finger_mask(t.fingers)] * n), np.full(n, t.min_fingers),
                     np.full(n, t.opposition), points, normals, labels, palmar_mask=hand_kit(hand).palmar,
                     palm_ids=hand.palm_vertex_ids.numpy(), needs_palm=np.full(n, t.palm),
                     mass_kg=object_mass_kg(mesh), cache=cache)


def test_filters_keep_a_good_grasp_and_reject_a_floating_hand(built, hand):
    out, _ = built
    d, mesh = _data(out)
    # The steadiest kept grasp: the simulation is chaotic near the limit (a kept grasp skinned
    # alone instead of in a batch can move centimetres more), so take the one with most margin.
    rows = np.flatnonzero(d["g_type"] != "hook")
    skins = _verts(hand, d["g_vec"][rows])
    with ObjectCache() as cache:
        sd = simulation_displacement_cm(skins, hand.faces_np, mesh, cache=cache, mass_kg=object_mass_kg(mesh))
    g = int(rows[np.argmin(sd)])
    good = skins[np.argmin(sd)]
    away = good.mean(0) / np.linalg.norm(good.mean(0))  # the object is centred at 0
    v = _judge(hand, np.stack([good, good + 0.10 * away]), mesh, d["g_intended_part"][g],
               GRASP_TYPES[str(d["g_type"][g])], d["obj_points"][0], d["obj_normals"][0], d["obj_labels"][0])
    assert v.keep.tolist() == [True, False]
    assert v.passed["penetration"][1] and not v.passed["fingers"][1]  # clear of the mug, touching nothing
    assert v.fingers[1].sum() == 0


def test_filters_reject_a_hand_inside_the_object(hand):
    box = trimesh.creation.box((0.08, 0.08, 0.08))
    mesh = PartMesh(box.vertices, box.faces, np.zeros(len(box.faces), np.int64), ("body",), "box")
    surf = sample_surface(mesh, 2048, seed=0)
    with torch.no_grad():
        rest = hand(torch.zeros(1, 48)).vertices[0].numpy().astype(np.float64)
    inside = rest - rest[hand.palm_vertex_ids.numpy()].mean(0)  # palm centre at the box centre
    v = _judge(hand, inside[None], mesh, 0, GRASP_TYPES["power_large"], surf.points, surf.normals, surf.labels)
    assert v.pd_cm[0] > FilterLimits().max_pd_cm and not v.passed["penetration"][0] and not v.keep[0]


def _box(size, category="box"):
    box = trimesh.creation.box(size)
    return PartMesh(box.vertices, box.faces, np.zeros(len(box.faces), np.int64), ("body",), category)


def _rest_hand_on_box(hand, palm_down: bool):
    """The flat rest hand lying on a box's top face, palm or back down, pressed 2 mm in."""
    with torch.no_grad():
        out = hand(torch.zeros(1, 48))
    v = out.vertices[0].numpy().astype(np.float64)
    n = palm_normal(out.joints[0, :16].numpy().astype(np.float64))
    down = n if palm_down else -n  # the side that faces the box
    axis = np.cross(down, [0.0, 0.0, -1.0])
    angle = np.arccos(np.clip(down @ [0.0, 0.0, -1.0], -1, 1))
    rot = trimesh.transformations.rotation_matrix(angle, axis if np.linalg.norm(axis) > 1e-9 else [1, 0, 0])[:3, :3]
    v = (v - v.mean(0)) @ rot.T
    return v - [0.0, 0.0, v[:, 2].min() - 0.05 + 0.002]  # the box top is at z = 0.05


def test_palmar_share_tells_the_palm_from_the_back_of_the_hand(hand):
    mesh = _box((0.3, 0.3, 0.1))
    kit = hand_kit(hand)
    hands = np.stack([_rest_hand_on_box(hand, True), _rest_hand_on_box(hand, False)])
    with ObjectCache() as cache:
        share = palmar_share(vertices_in_contact(hands, mesh, TOUCH_M, cache=cache), kit.palmar)
        far = palmar_share(vertices_in_contact(hands[:1] + [0.0, 0.0, 0.2], mesh, TOUCH_M, cache=cache), kit.palmar)
    assert share[0] >= FilterLimits().min_palmar > 0.5 > share[1]
    assert np.isnan(far[0])  # no contact: no share, which the filter rejects
    assert 0.4 < kit.palmar.mean() < 0.8  # pads, palm and sides, not the whole skin


def test_object_mass_comes_from_volume_and_density():
    small, big = _box((0.03, 0.03, 0.03), "mug"), _box((0.1, 0.1, 0.1), "mug")
    assert object_mass_kg(small) == pytest.approx(0.03**3 * 2400.0)  # a ceramic block
    assert object_mass_kg(big) == MASS_RANGE_KG[1]  # clamped
    assert object_mass_kg(_box((0.01, 0.01, 0.01), "bottle")) == MASS_RANGE_KG[0]
    open_box = trimesh.creation.box((0.05, 0.05, 0.05))
    open_box.faces = open_box.faces[1:]
    with pytest.raises(InputError, match="watertight"):
        object_mass_kg(PartMesh(open_box.vertices, open_box.faces, np.zeros(len(open_box.faces), np.int64),
                                ("body",), "mug"))
