"""Input views, prompts, seeds and grasp allocation of the evaluation."""
import numpy as np
import pytest

from t2g_core.eval import requests
from t2g_core.eval.objects import load_objects, resolve_data_dir, spread_indices
from t2g_core.errors import InputError
from t2g_core.text.prompt_parse import parse_prompt


@pytest.fixture(scope="module")
def mug(eval_data):
    return load_objects(eval_data, "test")[0]


def test_part_counts_cycle_over_the_parts():
    assert requests.part_counts(3, 20).tolist() == [7, 7, 6]
    assert requests.part_counts(2, 1).tolist() == [1, 0]


def test_spread_indices_go_round_robin_over_categories():
    cats = np.array(["mug", "mug", "knife", "bottle", "knife"])
    assert spread_indices(cats, None).tolist() == [0, 2, 3, 1, 4]
    assert spread_indices(cats, 2).tolist() == [0, 2]


def test_rotated_view_is_the_canonical_cloud_rotated_and_maps_back(mug):
    canonical = requests.input_view(mug, "canonical", "test", seed=1)
    rotated = requests.input_view(mug, "rotated", "test", seed=1)
    r = rotated.rotation
    assert np.allclose(r @ r.T, np.eye(3)) and not np.allclose(r, np.eye(3))
    assert canonical.points.shape == (2048, 3)
    assert np.allclose(rotated.points, canonical.points @ r.T)
    assert np.allclose(rotated.to_canonical(rotated.points), canonical.points)
    again = requests.input_view(mug, "rotated", "test", seed=1)
    assert np.array_equal(again.points, rotated.points)  # deterministic per seed
    assert not np.allclose(requests.input_view(mug, "rotated", "test", seed=2).rotation, r)


def test_partial_view_keeps_one_side_of_the_object(mug):
    view = requests.input_view(mug, "partial", "test", seed=0)
    assert np.array_equal(view.rotation, np.eye(3))
    assert 200 < len(view.points) < 0.8 * requests.PARTIAL_SOURCE_POINTS
    full = requests.input_view(mug, "canonical", "test", seed=0).points
    # Visible points face one camera: their centroid is off the object's centre.
    assert np.linalg.norm(view.points.mean(0) - full.mean(0)) > 0.005


def test_prompts_name_the_part_and_seeds_are_shared_across_rows(mug):
    for part, name in enumerate(mug.part_names):
        for style in ("template", "heldout"):
            parsed = parse_prompt(requests.prompt_for(mug, part, style, seed=0, split="test"))
            assert parsed.part == name
    assert requests.prompt_for(mug, 0, "heldout", 0, "test") == requests.prompt_for(mug, 0, "heldout", 0, "test")
    assert requests.request_seed(mug, 0, 0, "test") != requests.request_seed(mug, 1, 0, "test")


def test_gt_selection_cycles_over_parts(mug):
    sel = requests.gt_selection(mug, 4)
    parts = mug.gt_part[sel]
    assert len(sel) == min(4, len(mug.gt_part)) and len(set(sel.tolist())) == len(sel)
    assert set(parts[: len(mug.part_names)].tolist()) == set(np.unique(mug.gt_part).tolist())


def test_loaded_object_is_consistent(mug):
    assert mug.category == "mug" and mug.part_names == ("body", "handle")
    assert len(mug.mesh.face_labels) == len(mug.mesh.faces)
    assert mug.points.shape[0] == mug.labels.shape[0] and mug.labels.max() < len(mug.part_names)
    assert np.allclose(mug.points.mean(0), 0.0, atol=1e-3)  # canonical frame: centred on the samples


def test_missing_data_dir_says_how_to_build(tmp_path, monkeypatch):
    monkeypatch.delenv("T2G_DATA", raising=False)
    with pytest.raises(InputError, match="t2g data build"):
        resolve_data_dir(tmp_path / "nothing")
    monkeypatch.setenv("T2G_DATA", str(tmp_path))
    with pytest.raises(InputError, match=str(tmp_path)):
        resolve_data_dir(None)


def test_data_dir_from_environment(eval_data, monkeypatch):
    monkeypatch.setenv("T2G_DATA", str(eval_data))
    assert resolve_data_dir(None) == eval_data


def test_free_phrasings_cover_every_part_and_parse_to_it_or_fail_honestly():
    from t2g_core.domain import taxonomy
    from t2g_core.eval.free_prompts import free_prompts, sample_free_prompt

    bank = free_prompts()
    for cat in taxonomy.CATEGORIES:
        assert set(bank[cat.key]) == set(cat.parts), cat.key
        for part in cat.parts:
            phrasings = bank[cat.key][part]
            assert len(phrasings) >= 5 and len(set(phrasings)) == len(phrasings)
            assert all(p != taxonomy.template_prompt(cat.key, part) for p in phrasings)
    rng = np.random.default_rng(0)
    assert sample_free_prompt("mug", "handle", rng) in bank["mug"]["handle"]
    with pytest.raises(InputError, match="free phrasings"):
        sample_free_prompt("mug", "blade", rng)


def test_prompt_styles_are_deterministic_per_seed(mug):
    for style in ("template", "heldout", "free"):
        assert requests.prompt_for(mug, 1, style, 3, "test") == requests.prompt_for(mug, 1, style, 3, "test")
    with pytest.raises(InputError, match="prompt style"):
        requests.prompt_for(mug, 1, "poetry", 3, "test")


def test_objects_of_named_categories_only(seg_data):
    every = load_objects(seg_data, "test")
    assert {o.category for o in every} == {"mug", "knife"}
    knives = load_objects(seg_data, "test", categories=("knife",))
    assert [o.category for o in knives] == ["knife"] and knives[0].obj_id == next(
        o.obj_id for o in every if o.category == "knife")
    assert load_objects(seg_data, "test", categories=("bottle",)) == []
    assert [o.category for o in load_objects(seg_data, "test", 1, ("knife", "mug"))] == ["mug"]


def test_unknown_or_no_categories_are_refused():
    import argparse

    from t2g_core.cli.arg_types import category_list
    from t2g_core.eval import get_preset

    assert category_list(" bottle, mug,bottle") == ("bottle", "mug")
    with pytest.raises(argparse.ArgumentTypeError, match=r"unknown: \['teapot'\]\); choose among mug"):
        category_list("mug,teapot")
    with pytest.raises(argparse.ArgumentTypeError, match="name at least one known category"):
        category_list(" , ")
    for bad in (("teapot",), [], ()):
        with pytest.raises(InputError, match="name at least one known category"):
            get_preset("quick").with_overrides(categories=bad)
    assert get_preset("quick").with_overrides(categories=["mug"]).categories == ("mug",)
