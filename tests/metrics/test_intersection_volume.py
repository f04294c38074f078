import numpy as np
import pytest
import trimesh

from t2g_core import InputError
from t2g_core.metrics import ObjectCache, solid_intersection_volume_cm3
from t2g_core.metrics.voxels import filled_voxels

OFFSET = np.array([0.0013, 0.0021, 0.0007])  # keep the box faces off the voxel grid planes


def cap_cm3(radius, depth):
    return np.pi * depth**2 * (3 * radius - depth) / 3 * 1e6


def test_filled_voxels_sample_the_solid_not_a_shell():
    mesh = trimesh.creation.box((0.05, 0.04, 0.03))
    mesh.apply_translation(OFFSET)
    voxels = filled_voxels(mesh, 0.002)
    volume = voxels.occupancy.sum() * voxels.pitch**3
    assert volume == pytest.approx(mesh.volume, rel=0.05)
    centres = voxels.centres_in_box(mesh.bounds[0], mesh.bounds[1])
    assert len(centres) == voxels.occupancy.sum() and mesh.contains(centres).all()


@pytest.mark.parametrize("depth", [0.008, 0.012])
def test_sphere_in_box_matches_spherical_cap(box, sphere, depth):
    obj, mesh = box
    shifted = type(obj)(mesh.vertices + OFFSET, mesh.faces)
    hand = sphere.vertices + OFFSET + [0, 0, 0.02 + 0.02 - depth]
    siv = solid_intersection_volume_cm3(hand, sphere.faces, shifted, pitch_m=0.001)
    assert siv.shape == (1,)
    assert siv[0] == pytest.approx(cap_cm3(0.02, depth), rel=0.15)


def test_default_pitch_orders_grasps_and_reuses_cache(box, sphere):
    obj, _ = box
    # OFFSET: a voxel centre exactly on a hand vertex would make the ray-parity test ambiguous.
    hands = np.stack([sphere.vertices + [0, 0, 0.04 + 0.01], sphere.vertices + [0, 0, 0.03], sphere.vertices]) + OFFSET
    with ObjectCache() as cache:
        siv = solid_intersection_volume_cm3(hands, sphere.faces, obj, cache=cache)
        voxels = cache.voxels(obj, 0.005)
        again = solid_intersection_volume_cm3(hands, sphere.faces, obj, cache=cache)
        assert cache.voxels(obj, 0.005) is voxels
    np.testing.assert_array_equal(siv, again)
    assert siv[0] == 0.0 and 0 < siv[1] < siv[2]
    # The whole sphere is inside the box: SIV is the sphere's volume, up to sampling at 5 mm.
    assert siv[2] == pytest.approx(sphere.volume * 1e6, rel=0.25)


def test_open_hand_surface_is_refused(box, sphere):
    obj, _ = box
    with pytest.raises(InputError, match="closed"):
        solid_intersection_volume_cm3(sphere.vertices, sphere.faces[:-3], obj)
    with pytest.raises(InputError, match="pitch"):
        solid_intersection_volume_cm3(sphere.vertices, sphere.faces, obj, pitch_m=0.0)
