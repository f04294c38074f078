"""Procedural objects: closed, labelled, realistically sized, deterministic."""
from functools import lru_cache

import numpy as np
import pytest
from scipy import ndimage

from t2g_core import InputError
from t2g_core.data.objects import generate_object, list_categories, object_family, object_spec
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


def part_vertices(pm, part):
    return pm.vertices[np.unique(pm.faces[pm.face_labels == pm.part_names.index(part)])]


def largest_opening(pm, part: str, y: float, step: float = 0.0008) -> float:
    """Diameter (m) of the largest circle that fits in a hole through the slice y = const
    of the mesh, within the bounding box of ``part`` (the finger room a loop or handle leaves)."""
    verts = part_vertices(pm, part)
    lo, hi = verts[:, [0, 2]].min(0) - 3 * step, verts[:, [0, 2]].max(0) + 3 * step
    xs, zs = np.arange(lo[0], hi[0], step), np.arange(lo[1], hi[1], step)
    gx, gz = np.meshgrid(xs, zs, indexing="ij")
    inside = pm.to_trimesh().contains(np.stack([gx.ravel(), np.full(gx.size, y), gz.ravel()], 1))
    free = ~inside.reshape(gx.shape)
    comps, _ = ndimage.label(free)
    border = np.unique(np.concatenate([comps[0], comps[-1], comps[:, 0], comps[:, -1]]))
    holes = free & ~np.isin(comps, border)
    if not holes.any():
        return 0.0
    return 2 * step * ndimage.distance_transform_edt(holes).max()


@pytest.mark.parametrize("family", object_spec("mug").families)
def test_every_mug_handle_leaves_room_for_fingers(family):
    for seed in SEEDS[:2]:
        pm = generate_object("mug", seed, family)
        assert largest_opening(pm, "handle", 0.0) >= 0.02 - 1.5e-3, (family, seed)


def test_pan_handle_is_a_long_bar():
    for seed in SEEDS:
        pm = make("frying_pan", seed)
        handle = pm.vertices[np.unique(pm.faces[pm.face_labels == pm.part_names.index("handle")])]
        pan = pm.vertices[np.unique(pm.faces[pm.face_labels == pm.part_names.index("pan")])]
        assert handle[:, 0].max() - pan[:, 0].max() >= 0.14 - 1e-3


@pytest.mark.parametrize("category,part", [("knife", "blade"), ("scissors", "blades")])
def test_blades_are_at_least_2mm_thick(category, part):
    for seed in SEEDS:
        pm = make(category, seed)
        verts = pm.vertices[np.unique(pm.faces[pm.face_labels == pm.part_names.index(part)])]
        # Near the tip, away from handles and the pivot; one scissor half lies on each side of x = 0.
        tip = verts[verts[:, 2] > 0.85 * verts[:, 2].max()]
        for side in (tip[tip[:, 0] >= 0], tip[tip[:, 0] < 0]) if category == "scissors" else (tip,):
            assert 0.002 - 1e-6 <= np.ptp(side[:, 1]) <= 0.0031


@pytest.mark.parametrize("family", object_spec("scissors").families)
def test_every_scissors_loop_leaves_room_for_a_finger(family):
    for seed in SEEDS[:2]:
        pm = generate_object("scissors", seed, family)
        y_top = part_vertices(pm, "handles")[:, 1].max()
        for y in (0.8 * y_top, -0.8 * y_top):  # a slice through one half's loop only
            assert largest_opening(pm, "handles", y) >= 0.02 - 1.5e-3, (family, seed, y)


@pytest.mark.parametrize("category", ["bottle", "wine_glass"])
def test_thin_round_parts_are_big_enough_to_hold(category):
    # part -> (least height, least diameter) in metres: a fingertip pinch needs about 1 cm and 2 cm.
    least = {"bottle": {"neck": (0.008, 0.02), "cap": (0.008, 0.024)},
             "wine_glass": {"stem": (0.04, 0.007), "base": (0.003, 0.056)}}[category]
    for family in object_spec(category).families:
        for seed in SEEDS[:2]:
            pm = generate_object(category, seed, family)
            for part, (height, diameter) in least.items():
                v = part_vertices(pm, part)
                assert np.ptp(v[:, 2]) >= height and np.ptp(v[:, 0]) >= diameter, (family, seed, part)


@pytest.mark.parametrize("family", object_spec("bottle").families)
def test_every_bottle_neck_is_a_finger_tall_and_steps_in_under_its_cap(family):
    # Where neck and cap have one radius a depth cloud shows one cylinder: no model can split them.
    least_step = 0.0015 if family == "long_neck" else 0.002
    for seed in SEEDS:
        pm = generate_object("bottle", seed, family)
        neck, cap = part_vertices(pm, "neck"), part_vertices(pm, "cap")
        z_cap = cap[:, 2].min()
        radius = lambda v: np.hypot(v[:, 0], v[:, 1])  # noqa: E731
        neck_r = radius(neck[neck[:, 2] >= z_cap - 0.001]).max()
        cap_r = radius(cap[cap[:, 2] <= z_cap + 0.002]).max()
        assert cap_r - neck_r >= least_step - 2e-4, (family, seed, cap_r, neck_r)
        assert np.ptp(neck[:, 2]) >= 0.018 - 1e-3, (family, seed, np.ptp(neck[:, 2]))


def test_a_penlight_shows_which_end_is_its_head():
    # A slim barrel with like ends gives a depth cloud two like ends: the bezel and the tail clip tell them apart.
    for seed in SEEDS:
        pm = generate_object("flashlight", seed, "penlight")
        radius = lambda v: np.hypot(v[:, 0], v[:, 1])  # noqa: E731
        head, body = part_vertices(pm, "head"), part_vertices(pm, "body")
        barrel_r = np.median(radius(body))
        assert radius(head).max() >= 1.1 * barrel_r - 1e-4, (seed, radius(head).max(), barrel_r)
        clip = body[radius(body) > barrel_r + 1e-3]
        assert len(clip) and clip[:, 2].max() < 0.5 * np.ptp(pm.vertices[:, 2]), seed  # at the tail half


FAMILY_CASES = [(c, f) for c in list_categories() for f in object_spec(c).families]




@pytest.mark.parametrize("category", list_categories())
def test_three_or_more_families_drawn_from_seeds(category):
    families = object_spec(category).families
    assert len(families) >= 3 and len(set(families)) == len(families)
    drawn = [object_family(category, s) for s in range(200)]
    assert set(drawn) == set(families)  # every family is drawn
    assert max(drawn.count(f) for f in families) < 2.5 * 200 / len(families)  # roughly uniformly
    assert generate_object(category, 3).family == object_family(category, 3)


@pytest.mark.parametrize("category,family", FAMILY_CASES)
def test_every_family_is_valid_labelled_and_in_size(category, family):
    spec = object_spec(category)
    sizes = []
    for seed in (11, 12):
        pm = generate_object(category, seed, family)
        assert pm.family == family and pm.category == category
        tm = pm.to_trimesh()
        assert tm.is_watertight and tm.is_winding_consistent and tm.is_volume and tm.body_count == 1, seed
        assert 1_500 <= len(tm.faces) <= 20_000, len(tm.faces)
        assert set(np.unique(pm.face_labels)) == set(range(len(pm.part_names))), seed
        area = np.bincount(pm.face_labels, weights=tm.area_faces, minlength=len(pm.part_names))
        assert (area >= 5e-4).all() and (area / area.sum() >= 0.015).all(), area
        size = np.ptp(pm.vertices, axis=0)
        for axis, (a, b) in spec.extents.items():
            assert a - 1e-6 <= size[AXIS[axis]] <= b + 1e-6, (seed, axis, size)
        sizes.append(size)
        lo, hi = pm.vertices.min(0), pm.vertices.max(0)  # the canonical frame, as test_size_and_frame
        assert lo[2] == pytest.approx(0.0, abs=1e-9) and (lo[:2] < 0).all() and (hi[:2] > 0).all()
        if category != "scissors":
            assert np.abs(pm.vertices[pm.vertices[:, 2] < 0.002, :2].mean(0)).max() < 0.005
    assert not np.allclose(*sizes)


def test_unknown_family_is_an_input_error():
    with pytest.raises(InputError, match="known"):
        generate_object("mug", 0, "teapot")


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


@pytest.mark.parametrize("category", ["mug", "knife", "wine_glass", "bottle"])
def test_random_resting_pose_is_stable_on_the_table(category):
    from scipy.spatial import Delaunay

    from t2g_core.data.objects.rest_pose import random_resting_pose

    upright = generate_object(category, 4)
    stored = upright.vertices.copy()
    poses = set()
    for seed in range(6):
        posed, transform = random_resting_pose(upright, np.random.default_rng(seed))
        np.testing.assert_array_equal(upright.vertices, stored)  # the canonical mesh stays upright
        np.testing.assert_allclose(posed.vertices, stored @ transform[:3, :3].T + transform[:3, 3], atol=1e-12)
        assert posed.vertices[:, 2].min() == pytest.approx(0.0, abs=1e-12)
        assert (posed.family, posed.category) == (upright.family, upright.category)
        np.testing.assert_array_equal(posed.face_labels, upright.face_labels)
        tm = posed.to_trimesh()
        com = tm.center_mass
        assert np.abs(com[:2]).max() < 1e-9
        support = posed.vertices[posed.vertices[:, 2] < 1e-6, :2]
        assert len(support) >= 3 and Delaunay(support).find_simplex(com[:2]) >= 0  # over its support: stable
        poses.add(tuple(np.round(transform[:3, 2], 2)))
    assert len(poses) > 1
