"""The gripper simulation check in real PyBullet: a box grasped across holds; too wide or off it fails."""
import math

import numpy as np
import pytest
import trimesh

from t2g_core.errors import InputError
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.gripper import GripperConfig
from t2g_core.metrics import ObjectCache, gripper_hold, object_mass_kg
from t2g_core.metrics.mass import MASS_RANGE_KG

MIN_MASS_KG, MAX_MASS_KG = MASS_RANGE_KG


def _box(extents) -> PartMesh:
    box = trimesh.creation.box(extents=extents)
    return PartMesh(np.asarray(box.vertices), np.asarray(box.faces), np.zeros(len(box.faces), np.int64), ("body",))


def _pose(origin, x, z) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 2] = x, z
    pose[:3, 1] = np.cross(z, x)
    pose[:3, 3] = origin
    return pose


# approach from +y (z = -y), closing along x, centre 1 cm inside the box's +y face
ACROSS = _pose([0.0, 0.04, 0.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0])


@pytest.fixture(scope="module")
def cache():
    with ObjectCache() as c:
        yield c


def test_box_grasped_across_its_width_holds(cache):
    box = _box((0.05, 0.10, 0.15))
    held = gripper_hold(ACROSS[None], np.array([0.055]), box, cache=cache)
    assert held.tolist() == [True]
    # heavier than the clamp allows, still held by 70 N per finger
    assert gripper_hold(ACROSS[None], np.array([0.055]), box, mass_kg=1.0, cache=cache).tolist() == [True]


def test_too_wide_or_off_the_object_fails(cache):
    box = _box((0.05, 0.10, 0.15))
    off = ACROSS.copy()
    off[:3, 3] = [0.0, 0.2, 0.0]  # 15 cm off the box: the fingers close on air and the box falls
    wide = _pose([0.0, 0.04, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0])  # across the 15 cm side
    nan = np.full((4, 4), np.nan)
    held = gripper_hold(np.stack([off, wide, nan]), np.array([0.055, 0.155, 0.05]), box, cache=cache)
    assert held.tolist() == [False, False, False]


def test_a_gripper_weaker_than_the_load_drops_it(cache):
    box = _box((0.05, 0.10, 0.15))
    weak = GripperConfig(force_n=0.5, friction=0.2)
    assert gripper_hold(ACROSS[None], np.array([0.055]), box, mass_kg=1.0, config=weak, cache=cache).tolist() == [False]


def test_mass_from_volume_is_clamped(cache):
    assert object_mass_kg(_box((0.05, 0.10, 0.15)), cache=cache) == pytest.approx(0.05 * 0.10 * 0.15 * 500.0)
    assert object_mass_kg(_box((0.01, 0.01, 0.01)), cache=cache) == MIN_MASS_KG
    assert object_mass_kg(_box((0.3, 0.3, 0.3)), cache=cache) == MAX_MASS_KG


def test_bad_arguments_are_input_errors(cache):
    box = _box((0.05, 0.10, 0.15))
    with pytest.raises(InputError, match="mass_kg"):
        gripper_hold(ACROSS[None], np.array([0.055]), box, mass_kg=-1.0, cache=cache)
    with pytest.raises(InputError, match="poses"):
        gripper_hold(ACROSS, np.array([0.055]), box, cache=cache)
    with pytest.raises(InputError, match="gravity"):
        gripper_hold(ACROSS[None], np.array([0.055]), box, gravity_dir=(0, 0, 0), cache=cache)
    assert math.isfinite(object_mass_kg(box, cache=cache))
