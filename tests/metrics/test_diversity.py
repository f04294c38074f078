import numpy as np
import pytest

from t2g_core import InputError
from t2g_core.metrics import diversity
from t2g_core.metrics.diversity import entropy_over_seeds


def test_identical_grasps_have_zero_entropy_and_size():
    joints = np.tile(np.random.default_rng(0).normal(size=(1, 21, 3)) * 0.05, (40, 1, 1))
    entropy, size = diversity(joints)
    assert entropy == 0.0 and size == pytest.approx(0.0, abs=1e-9)


def test_twenty_separated_groups_reach_ln_20():
    rng = np.random.default_rng(1)
    centres = rng.normal(size=(20, 21, 3)) * 0.5  # metres apart
    jitter = rng.normal(size=(20, 6, 21, 3)) * 0.001
    joints = (centres[:, None] + jitter).reshape(-1, 21, 3)
    entropy, size = diversity(joints)
    assert entropy == pytest.approx(np.log(20), abs=1e-9)
    # Each sample lies about |N(0, 0.1 cm)| over 63 dims from its group mean.
    expected = np.linalg.norm((jitter - jitter.mean(axis=1, keepdims=True)) * 100, axis=(2, 3)).mean()
    assert size == pytest.approx(expected, rel=1e-6)


def test_uneven_groups_and_few_samples():
    rng = np.random.default_rng(2)
    centres = rng.normal(size=(2, 21, 3))
    joints = np.concatenate([np.repeat(centres[:1], 30, axis=0), np.repeat(centres[1:], 10, axis=0)])
    entropy, _ = diversity(joints, num_clusters=2)
    assert entropy == pytest.approx(-(0.75 * np.log(0.75) + 0.25 * np.log(0.25)))
    few = rng.normal(size=(5, 21, 3))
    assert diversity(few) == (pytest.approx(np.log(5)), 0.0)  # clusters = min(20, G)
    assert diversity(joints, seed=3) == diversity(joints, seed=3)


def test_entropy_over_seeds_averages_the_clusterings_of_one_set():
    rng = np.random.default_rng(4)
    separated = (rng.normal(size=(20, 21, 3))[:, None] * 0.5 + rng.normal(size=(20, 3, 21, 3)) * 0.001)
    mean, std = entropy_over_seeds(separated.reshape(-1, 21, 3))
    assert mean == pytest.approx(np.log(20), abs=1e-9) and std == pytest.approx(0.0, abs=1e-9)
    # A blob without cluster structure: each seed's k-means cuts it differently.
    blob = rng.normal(size=(200, 21, 3)) * 0.05
    mean, std = entropy_over_seeds(blob, seeds=5)
    each = [diversity(blob, seed=s)[0] for s in range(5)]
    assert mean == pytest.approx(np.mean(each)) and std == pytest.approx(np.std(each)) and std > 0
    assert entropy_over_seeds(blob, seeds=1) == (pytest.approx(each[0]), 0.0)
    with pytest.raises(InputError, match="seeds"):
        entropy_over_seeds(blob, seeds=0)


def test_bad_joints_are_refused():
    with pytest.raises(InputError, match="21"):
        diversity(np.zeros((4, 16, 3)))
