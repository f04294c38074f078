"""Instance splits: disjoint seed blocks, unseen categories only in 'unseen'."""
import pytest

from t2g_core import InputError
from t2g_core.domain.splits import SPLIT_SIZE, instance_seeds, split_of_seed, splits_for
from t2g_core.domain.taxonomy import CATEGORIES, seen_categories, unseen_categories

SEEN_SPLITS = ("train", "val", "test")


def test_seen_splits_are_disjoint_and_deterministic():
    for cat in seen_categories():
        blocks = {s: instance_seeds(cat.key, s, 500) for s in SEEN_SPLITS}
        assert all(len(set(b)) == 500 for b in blocks.values())
        assert not set(blocks["train"]) & set(blocks["val"])
        assert not set(blocks["train"]) & set(blocks["test"])
        assert not set(blocks["val"]) & set(blocks["test"])
        assert blocks == {s: instance_seeds(cat.key, s, 500) for s in SEEN_SPLITS}
        for split, seeds in blocks.items():
            assert {split_of_seed(x) for x in seeds} == {split}


def test_a_larger_split_extends_a_smaller_one():
    assert instance_seeds("mug", "train", 1000)[:10] == instance_seeds("mug", "train", 10)


def test_unseen_categories_only_in_unseen():
    for cat in unseen_categories():
        assert splits_for(cat.key) == ("unseen",)
        seeds = instance_seeds(cat.key, "unseen", 50)
        assert {split_of_seed(x) for x in seeds} == {"unseen"}
        for split in SEEN_SPLITS:
            with pytest.raises(InputError, match="unseen"):
                instance_seeds(cat.key, split, 1)
    for cat in seen_categories():
        assert "unseen" not in splits_for(cat.key)
        with pytest.raises(InputError):
            instance_seeds(cat.key, "unseen", 1)


def test_no_train_seed_is_ever_an_unseen_seed():
    train = {x for c in seen_categories() for x in instance_seeds(c.key, "train", 2000)}
    unseen = {x for c in unseen_categories() for x in instance_seeds(c.key, "unseen", 2000)}
    assert not train & unseen
    assert {c.key for c in CATEGORIES} == {c.key for c in seen_categories()} | {c.key for c in unseen_categories()}


@pytest.mark.parametrize("args,match", [
    (("teapot", "train", 3), "category"),
    (("mug", "holdout", 3), "split"),
    (("mug", "train", -1), "count"),
    (("mug", "train", SPLIT_SIZE + 1), "count"),
    (("mug", "train", 2.0), "count"),
])
def test_bad_arguments_are_input_errors(args, match):
    with pytest.raises(InputError, match=match):
        instance_seeds(*args)


def test_zero_count_and_out_of_range_seed():
    assert instance_seeds("bottle", "val", 0) == []
    with pytest.raises(InputError):
        split_of_seed(-1)
    with pytest.raises(InputError):
        split_of_seed(4 * SPLIT_SIZE)
