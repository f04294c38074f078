"""The hold check: the SD test's simulation on a cloud and a hand given bone by bone."""
from __future__ import annotations

import numpy as np
import pybullet
import pytest
import trimesh

from t2g_core.errors import InputError
from t2g_core.metrics.simulation import FAILED_SD_CM
from t2g_core.pipeline import hold_check
from t2g_core.pipeline.hold_check import HOLD_STOP_CM, hold_displacement_cm
from t2g_core.pipeline.scoring import rank_key


@pytest.fixture(scope="module")
def box_cloud():
    return trimesh.creation.box((0.04, 0.04, 0.04)).sample(1500, seed=0)


def _tray(z: float) -> np.ndarray:
    """A 'hand' of two bones: a 10 x 10 cm plate 5 mm thick, its top at height z, split in two halves (one bone each)."""
    xy = np.stack(np.meshgrid(np.linspace(-0.05, 0.05, 6), np.linspace(-0.05, 0.05, 6)), -1).reshape(-1, 2)
    return np.concatenate([np.c_[xy, np.full(len(xy), z)], np.c_[xy, np.full(len(xy), z - 0.005)]])


def test_an_object_resting_on_the_hand_stays_and_one_without_support_falls(box_cloud):
    tray = _tray(-0.0215)
    bones = (tray[:, 0] > 0).astype(np.int64)
    held, away = hold_displacement_cm(np.stack([tray, tray + [0.0, 0.0, -0.2]]), bones, box_cloud)
    assert held < 0.5
    assert away > HOLD_STOP_CM  # the fall is stopped soon after the limit
    sideways = hold_displacement_cm(tray[None], bones, box_cloud, gravity_dir=(1.0, 0.0, 0.0))[0]
    assert sideways > HOLD_STOP_CM  # gravity along +x: the tray below does not hold it


def test_each_candidate_starts_from_the_object_at_rest(box_cloud):
    """One world serves many candidates (made again every HANDS_PER_WORLD): the object is put back
    where it started before each hand, so a hand that holds nothing after many that held it sees it
    fall, and a grasp scores the same wherever it comes in the list."""
    tray = _tray(-0.0215)
    bones = (tray[:, 0] > 0).astype(np.int64)
    away = tray + [0.0, 0.0, -0.2]
    moved = hold_displacement_cm(np.stack([tray] * 80 + [away, tray]), bones, box_cloud)
    assert moved[-2] > HOLD_STOP_CM
    np.testing.assert_allclose(moved[:80], moved[0], atol=1e-6)
    np.testing.assert_allclose(moved[-1], moved[0], atol=1e-6)
    assert hold_displacement_cm(np.zeros((0, len(tray), 3)), bones, box_cloud).shape == (0,)


def test_a_hand_scores_the_same_in_any_batch(box_cloud):
    """Neither the order of the hands nor the rest pose naming the hulls' corners ties one hand's
    figure to the others'."""
    tray = _tray(-0.0215)
    bones = (tray[:, 0] > 0).astype(np.int64)
    rng = np.random.default_rng(0)
    hands = tray + rng.normal(0.0, 0.002, (6, *tray.shape)) + rng.uniform(-0.01, 0.01, (6, 1, 3))
    for reference in (None, tray):
        moved = hold_displacement_cm(hands, bones, box_cloud, reference=reference)
        np.testing.assert_array_equal(hold_displacement_cm(hands[::-1], bones, box_cloud, reference=reference)[::-1],
                                      moved)
        np.testing.assert_array_equal(hold_displacement_cm(hands[3:], bones, box_cloud, reference=reference), moved[3:])


def test_a_diverged_simulation_leaves_the_next_hands_a_sound_world(box_cloud, monkeypatch):
    tray = _tray(-0.0215)
    bones = (tray[:, 0] > 0).astype(np.int64)
    hands = np.stack([tray, tray + [0.0, 0.0, -0.2], tray, tray])
    alone = hold_displacement_cm(hands, bones, box_cloud)
    real, calls = hold_check.measure_fall, []

    def diverging(client, body, start, stop_above_m):
        calls.append(body)
        if len(calls) == 2:  # the second hand's simulation blows up and leaves NaN in the world
            pybullet.resetBaseVelocity(body, [float("nan")] * 3, [float("nan")] * 3, physicsClientId=client)
            for _ in range(5):
                pybullet.stepSimulation(physicsClientId=client)
            return float("nan")
        return real(client, body, start, stop_above_m)

    monkeypatch.setattr(hold_check, "measure_fall", diverging)
    moved = hold_displacement_cm(hands, bones, box_cloud)
    assert moved[1] == FAILED_SD_CM
    np.testing.assert_array_equal(moved[[0, 2, 3]], alone[[0, 2, 3]])


def test_a_reference_of_another_shape_is_refused(box_cloud):
    tray = _tray(-0.0215)
    bones = (tray[:, 0] > 0).astype(np.int64)
    with pytest.raises(InputError, match="reference must be"):
        hold_displacement_cm(tray[None], bones, box_cloud, reference=tray[:-1])
    with pytest.raises(InputError, match="no solid"):
        hold_displacement_cm(tray[None], bones, box_cloud, reference=np.zeros_like(tray))
    flat = tray.copy()
    flat[:, 2] = 0.0
    assert hold_displacement_cm(flat[None], bones, box_cloud)[0] == FAILED_SD_CM  # no bone spans a solid


def test_bad_gravity_is_refused(box_cloud):
    tray = _tray(-0.0215)
    with pytest.raises(InputError, match="gravity"):
        hold_displacement_cm(tray[None], np.zeros(len(tray), np.int64), box_cloud, gravity_dir=(0.0, 0.0, 0.0))


def test_the_ranking_puts_a_grasp_that_holds_first():
    share, pen, tip = np.array([1.0, 1.0]), np.zeros(2), np.zeros(2)
    key = rank_key(share, pen, tip, hold_cm=np.array([3.2, 0.1]))
    assert key[1] > key[0]
    np.testing.assert_allclose(rank_key(share, pen, tip), [1.0, 1.0])
