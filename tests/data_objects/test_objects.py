"""Procedural objects: closed, labelled, realistically sized, deterministic."""
from functools import lru_cache

import numpy as np
import pytest

from t2g_core import InputError
from t2g_core.data.objects import generate_object, list_categories, object_spec
from t2g_core.domain.taxonomy import CATEGORIES, CATEGORY_BY_KEY

SEEDS = (0, 1, 2, 1_000_003)
AXIS = {"x": 0, "y": 1, "z": 2}


@lru_cache(maxsize=None)
def make(category: str, seed: int):
    return generate_object(category, seed)


CASES = [(c, s) for c in list_categories() for s in SEEDS]


def test_every_taxonomy_category_has_a_generator():
    assert list_categories() == tuple(c.key for c in CATEGORIES)


@pytest.mark.parametrize("category,seed", CASES)
def test_mesh_is_one_closed_volume(category, seed):
    tm = make(category, seed).to_trimesh()
    assert tm.is_watertight and tm.is_winding_consistent and tm.is_volume
    assert tm.body_count == 1
    assert tm.volume > 0
    assert 2_000 <= len(tm.faces) <= 20_000


@pytest.mark.parametrize("category,seed", CASES)
def test_every_face_labelled_and_every_part_present(category, seed):
    pm = make(category, seed)
    assert pm.category == category
    assert pm.part_names == CATEGORY_BY_KEY[category].parts
    assert pm.face_labels.shape == (len(pm.faces),)
    assert pm.face_labels.min() >= 0 and pm.face_labels.max() < len(pm.part_names)
    area = pm.to_trimesh().area_faces
    per_part = np.bincount(pm.face_labels, weights=area, minlength=len(pm.part_names))
    # Graspable and not a sliver: >= 1.5 % of the surface and >= 5 cm^2 each.
    assert (per_part / per_part.sum() >= 0.015).all(), per_part / per_part.sum()
    assert (per_part >= 5e-4).all(), per_part


@pytest.mark.parametrize("category,seed", CASES)
def test_size_and_frame(category, seed):
    pm = make(category, seed)
    lo, hi = pm.vertices.min(0), pm.vertices.max(0)
    for axis, (a, b) in object_spec(category).extents.items():
        size = hi[AXIS[axis]] - lo[AXIS[axis]]
        assert a - 1e-6 <= size <= b + 1e-6, (axis, size)
    assert lo[2] == pytest.approx(0.0, abs=1e-9)  # rests on z = 0
    # The main axis is z through the origin; except for scissors (two loops side by side)
    # the lowest 2 mm of the object (a base, a butt, a tail) is centred on it.
    assert (lo[:2] < 0).all() and (hi[:2] > 0).all()
    if category != "scissors":
        base = pm.vertices[pm.vertices[:, 2] < 0.002]
        assert np.abs(base[:, :2].mean(0)).max() < 0.005


@pytest.mark.parametrize("category", list_categories())
def test_same_seed_same_mesh_other_seed_other_size(category):
    a, b = generate_object(category, 7), generate_object(category, 7)
    np.testing.assert_array_equal(a.vertices, b.vertices)
    np.testing.assert_array_equal(a.faces, b.faces)
    np.testing.assert_array_equal(a.face_labels, b.face_labels)
    sizes = {tuple(np.round(np.ptp(make(category, s).vertices, axis=0), 4)) for s in SEEDS}
    assert len(sizes) == len(SEEDS)


def test_mug_handle_leaves_room_for_fingers():
    for seed in SEEDS:
        pm = make("mug", seed)
        tm = pm.to_trimesh()
        handle = pm.vertices[np.unique(pm.faces[pm.face_labels == pm.part_names.index("handle")])]
        z_mid = 0.5 * (handle[:, 2].min() + handle[:, 2].max())
        # Walk out along +x at the handle's mid height from just outside the body.
        body = pm.vertices[np.unique(pm.faces[pm.face_labels == pm.part_names.index("body")])]
        near = body[np.abs(body[:, 2] - z_mid) < 0.004]
        start = near[:, 0].max() + 1e-4
        hits, _, _ = tm.ray.intersects_location([[start, 0.0, z_mid]], [[1.0, 0.0, 0.0]])
        assert len(hits), "the ray should meet the handle"
        assert hits[:, 0].min() - start >= 0.02 - 1e-3


def test_pan_handle_is_a_long_bar():
    for seed in SEEDS:
        pm = make("frying_pan", seed)
        handle = pm.vertices[np.unique(pm.faces[pm.face_labels == pm.part_names.index("handle")])]
        pan = pm.vertices[np.unique(pm.faces[pm.face_labels == pm.part_names.index("pan")])]
        assert handle[:, 0].max() - pan[:, 0].max() >= 0.15 - 1e-3


@pytest.mark.parametrize("category,part", [("knife", "blade"), ("scissors", "blades")])
def test_blades_are_at_least_2mm_thick(category, part):
    for seed in SEEDS:
        pm = make(category, seed)
        verts = pm.vertices[np.unique(pm.faces[pm.face_labels == pm.part_names.index(part)])]
        # Near the tip, away from handles and the pivot; one scissor half lies on each side of x = 0.
        tip = verts[verts[:, 2] > 0.85 * verts[:, 2].max()]
        for side in (tip[tip[:, 0] >= 0], tip[tip[:, 0] < 0]) if category == "scissors" else (tip,):
            assert 0.002 - 1e-6 <= np.ptp(side[:, 1]) <= 0.0031


@pytest.mark.parametrize("bad", ["teapot", "", "Mug"])
def test_unknown_category_is_an_input_error(bad):
    with pytest.raises(InputError, match="known"):
        generate_object(bad, 0)


@pytest.mark.parametrize("bad", [-1, 1.5, "3", True, None])
def test_bad_seed_is_an_input_error(bad):
    with pytest.raises(InputError, match="seed"):
        generate_object("mug", bad)


@pytest.mark.slow
@pytest.mark.parametrize("category", list_categories())
def test_many_seeds_stay_valid(category):
    spec = object_spec(category)
    for seed in range(200):
        pm = generate_object(category, seed)
        tm = pm.to_trimesh()
        assert tm.is_volume and tm.body_count == 1, seed
        size = np.ptp(pm.vertices, axis=0)
        for axis, (a, b) in spec.extents.items():
            assert a - 1e-6 <= size[AXIS[axis]] <= b + 1e-6, (seed, axis)
        assert set(np.unique(pm.face_labels)) == set(range(len(pm.part_names))), seed
