"""Dataset reader: items, grouping, centring, consistent augmentation, determinism, collates."""
import numpy as np
import pytest
import torch

from t2g_core.data.dataset import (
    GraspDataset, PartSegDataset, SplitData, ViewOptions, collate_grasps, collate_parts, draw_view, read_manifest,
    rest_root_joints,
)
from t2g_core.errors import InputError
from t2g_core.models.canonical import canonical_rotation


@pytest.fixture(scope="module")
def split(tiny_data):
    return SplitData.load(tiny_data, "train")


def test_split_reading_and_vocabulary(split, tiny_data):
    assert split.num_objects == 4 and split.num_grasps == 4 * 2 * 6
    assert split.vocabulary() == {"knife": ["blade", "handle"], "mug": ["body", "handle"]}
    assert split.hand_names() == ["openhand"]
    assert len(read_manifest(tiny_data)["hash"]) == 64
    with pytest.raises(InputError):
        SplitData.load(tiny_data, "test")
    with pytest.raises(InputError):
        ViewOptions(text_style="poetic")


def test_grasp_items_group_one_object_and_cover_every_grasp(split):
    opts = ViewOptions(num_points=256, rotate=False, partial_prob=0.0, text_style="template")
    ds = GraspDataset(split, opts, grasps_per_cloud=4, seed=0)
    seen = np.concatenate(ds.groups)
    assert len(ds) == 12 and sorted(seen) == list(range(split.num_grasps))
    for gids in ds.groups:
        assert len(set(split.a["g_obj"][gids])) == 1
    item = ds[0]
    assert item["points"].shape == (256, 3) and item["normals"].shape == (256, 3)
    assert item["grasps"].shape == (4, 66) and len(item["prompts"]) == 4
    assert item["points"].mean(0).abs().max() < 0.02  # centred (on the observed points)
    gids = ds.groups[0]
    obj = split.a["g_obj"][gids[0]]
    cat = split.a["obj_category"][obj]
    for p, g in zip(item["prompts"], gids):
        assert p == f"Grasp the {split.part_name(obj, split.a['g_part'][g])} of the {cat}"
    ds.set_epoch(1)
    assert not all(np.array_equal(a, b) for a, b in zip(ds.groups, GraspDataset(split, ds.opts, seed=0).groups))


def test_grasps_of_one_view_naming_the_same_part_share_one_phrasing(split):
    opts = ViewOptions(num_points=64, rotate=False, partial_prob=0.0, text_style="personalised")
    ds = GraspDataset(split, opts, grasps_per_cloud=4, seed=0)
    mixed_parts = 0
    for i, gids in enumerate(ds.groups):
        obj = split.a["g_obj"][gids[0]]
        parts = [split.part_name(obj, split.a["g_part"][g]) for g in gids]
        prompts = ds[i]["prompts"]
        by_part = {}
        for part, prompt in zip(parts, prompts):
            assert by_part.setdefault(part, prompt) == prompt  # one phrasing per part of the item
        mixed_parts += len(by_part) > 1
        if len(by_part) > 1:
            assert len(set(by_part.values())) == len(by_part)  # each part its own words
    assert mixed_parts  # the tiny data has items with grasps on two parts


def test_rotated_partial_views_keep_grasps_attached_to_the_object(split):
    opts = ViewOptions(num_points=256, rotate=True, partial_prob=1.0)
    root = np.random.default_rng(0).normal(scale=0.02, size=(split.num_grasps, 3))
    ds = GraspDataset(split, opts, grasps_per_cloud=2, seed=5, root_joints=root)
    item = ds[3]
    gids = ds.groups[3]
    obj = split.a["g_obj"][gids[0]]
    full = split.a["obj_points"][obj].astype(np.float64)
    # Recover the rotation + centring from the rng the item used, then check the root joints.
    idx, rot, c = draw_view(full, opts, ds._rng(3))
    np.testing.assert_allclose(item["points"].numpy(), full[idx] @ rot.T - c, atol=1e-5)
    assert len(np.unique(idx)) < len(full)  # a partial view
    g0 = split.a["g_vec"][gids].astype(np.float64)
    got = item["grasps"].numpy().astype(np.float64)
    root_before = g0[:, 58:61] + root[gids]
    root_after = got[:, 58:61] + root[gids]
    np.testing.assert_allclose(root_after, root_before @ rot.T - c, atol=1e-5)
    # Same (seed, epoch, index) -> same item.
    again = ds[3]
    assert torch.equal(again["points"], item["points"]) and again["prompts"] == item["prompts"]


def test_canonical_views_are_the_same_for_any_rotation_and_carry_their_grasps(split):
    opts = ViewOptions(num_points=256, rotate=True, partial_prob=0.0)
    root = np.random.default_rng(0).normal(scale=0.02, size=(split.num_grasps, 3))
    ds = GraspDataset(split, opts, grasps_per_cloud=2, seed=5, root_joints=root, canonical=True)
    item = ds[3]
    gids = ds.groups[3]
    obj = split.a["g_obj"][gids[0]]
    full = split.a["obj_points"][obj].astype(np.float64)
    idx, rot, c = draw_view(full, opts, ds._rng(3))
    view = full[idx] @ rot.T - c
    to_canon = canonical_rotation(view)
    assert np.linalg.det(to_canon) == pytest.approx(1.0)
    np.testing.assert_allclose(item["points"].numpy(), view @ to_canon.T, atol=1e-5)
    g0 = split.a["g_vec"][gids].astype(np.float64)
    root_after = item["grasps"].numpy().astype(np.float64)[:, 58:61] + root[gids]
    np.testing.assert_allclose(root_after, ((g0[:, 58:61] + root[gids]) @ rot.T - c) @ to_canon.T, atol=1e-5)
    # Another epoch draws another rotation; the canonical cloud is the same (same object, full view).
    ds.set_epoch(1)
    other = next(ds[i] for i, g in enumerate(ds.groups) if split.a["g_obj"][g[0]] == obj)
    a, b = np.sort(item["points"].numpy(), axis=0), np.sort(other["points"].numpy(), axis=0)
    assert np.abs(a - b).mean() < 0.002  # resampled points differ; their layout along the axes does not


def test_root_joints_default_to_the_hand_model(split):
    betas = split.a["g_vec"][:5, 48:58]
    j0 = rest_root_joints(split.a["g_hand"][:5], betas)
    assert j0.shape == (5, 3) and np.isfinite(j0).all()
    ds = GraspDataset(split, ViewOptions(num_points=64), seed=0)
    np.testing.assert_allclose(ds.root_joints[:5], j0)
    stats = ds.stats_vectors()
    assert stats.shape == (split.num_grasps, 66)
    assert not np.allclose(stats[:, :3], split.a["g_vec"][:, :3])  # rotated


def test_partseg_items_and_collates(split):
    ds = PartSegDataset(split, ViewOptions(num_points=128, rotate=True, partial_prob=0.0, text_style="template"), seed=0)
    assert len(ds) == 8
    item = ds[1]
    obj, part = ds.items[1]
    assert item["mask"].dtype == torch.bool and item["mask"].shape == (128,)
    assert split.part_name(obj, part) in item["prompt"]
    # Labels: first part is x < 0 in the canonical frame, so masks follow the points' labels.
    assert 0 < item["mask"].float().mean() < 1
    batch = collate_parts([ds[0], ds[1], ds[2]])
    assert batch["points"].shape == (3, 128, 3) and batch["masks"].shape == (3, 128) and len(batch["prompts"]) == 3
    gds = GraspDataset(split, ViewOptions(num_points=128, rotate=False), grasps_per_cloud=3, seed=0)
    gb = collate_grasps([gds[0], gds[1]])
    assert gb["points"].shape == (2, 128, 3) and gb["grasps"].shape == (6, 66)
    assert gb["cloud_index"].tolist() == [0, 0, 0, 1, 1, 1] and len(gb["prompts"]) == 6


def test_personalised_prompts_use_paraphrases(split):
    pytest.importorskip("t2g_core.text.paraphrase")
    ds = PartSegDataset(split, ViewOptions(num_points=64, text_style="personalised"), seed=0)
    templates = {f"Grasp the {split.part_name(o, p)} of the {split.a['obj_category'][o]}" for o, p in ds.items}
    prompts = [ds[i]["prompt"] for i in range(len(ds))]
    assert not set(prompts) & templates and len(set(prompts)) > 1


def test_personalised_prompts_come_from_a_bounded_pool(split):
    pytest.importorskip("t2g_core.text.paraphrase")
    ds = PartSegDataset(split, ViewOptions(num_points=64, text_style="personalised", prompt_pool=3), seed=0)
    prompts = set()
    for epoch in range(6):
        ds.set_epoch(epoch)
        prompts |= {ds[i]["prompt"] for i in range(len(ds)) if ds.items[i] == ds.items[0]}
    assert 1 < len(prompts) <= 3
    mixed = PartSegDataset(split, ViewOptions(num_points=64, text_style="mixed", personalised_ratio=0.5), seed=0)
    styles = set()
    for epoch in range(3):
        mixed.set_epoch(epoch)
        styles |= {mixed[i]["prompt"].startswith("Grasp the ") for i in range(len(mixed))}
    assert styles == {True, False}  # template and personalised prompts


def test_view_defaults_are_t2g_trains(monkeypatch, tmp_path):
    import argparse

    import t2g_core.training.trainer as trainer
    from t2g_core.cli import train as train_cli
    from t2g_core.data.view_options import DEPTH_CAMERA

    seen = []
    monkeypatch.setattr(trainer, "train", lambda opts: seen.append(opts) or {"rank": 1})
    ap = argparse.ArgumentParser()
    train_cli.register(ap.add_subparsers())
    base = ["train", "diffusion", "--data", str(tmp_path), "--out", str(tmp_path)]
    for extra in ([], ["--depth-camera", "--holes", "2"]):
        args = ap.parse_args(base + extra)
        args.func(args)
    assert seen[0].view == ViewOptions() and seen[0].view.partial_prob > 0 and seen[0].view.text_style == "mixed"
    assert seen[1].view == ViewOptions(**{**DEPTH_CAMERA, "holes": 2})
    with pytest.raises(InputError):
        ViewOptions(density_jitter=1.5)


def test_views_without_artefacts_are_unchanged_and_clean(split):
    from t2g_core.data.dataset import draw_sensor_view

    full = split.a["obj_points"][0].astype(np.float64)
    opts = ViewOptions(num_points=256, partial_prob=1.0)
    v = draw_sensor_view(full, opts, np.random.default_rng(7))
    idx, rot, c = draw_view(full, opts, np.random.default_rng(7))
    np.testing.assert_array_equal(v.idx, idx)
    np.testing.assert_array_equal(v.rot, rot)
    assert not v.offsets.any()


def test_depth_camera_views_are_noisy_holed_and_keep_grasps_attached(split):
    from t2g_core.data.dataset import draw_sensor_view
    from t2g_core.data.view_options import DEPTH_CAMERA

    clean = ViewOptions(num_points=512, rotate=True, partial_prob=1.0)
    noisy = ViewOptions(num_points=512, rotate=True, partial_prob=1.0, **DEPTH_CAMERA)
    full = split.a["obj_points"][0].astype(np.float64)
    normals = split.a["obj_normals"][0].astype(np.float64)
    kept_clean = [len(np.unique(draw_sensor_view(full, clean, np.random.default_rng(s)).idx)) for s in range(12)]
    views_ = [draw_sensor_view(full, noisy, np.random.default_rng(s), normals) for s in range(12)]
    kept_noisy = [len(np.unique(v.idx)) for v in views_]
    assert np.mean(kept_noisy) < 0.85 * np.mean(kept_clean)  # density, holes, patches and the table thin the view
    err = np.concatenate([np.linalg.norm(v.offsets, axis=1) for v in views_])
    assert 2e-4 < np.median(err) < 0.01  # millimetre depth noise at tabletop range
    # The item's points are the drawn view and its grasps follow the same rigid motion.
    root = np.random.default_rng(0).normal(scale=0.02, size=(split.num_grasps, 3))
    ds = GraspDataset(split, noisy, grasps_per_cloud=2, seed=5, root_joints=root)
    item, gids = ds[2], ds.groups[2]
    obj = split.a["g_obj"][gids[0]]
    pts = split.a["obj_points"][obj].astype(np.float64)
    v = draw_sensor_view(pts, noisy, ds._rng(2), split.a["obj_normals"][obj].astype(np.float64))
    np.testing.assert_allclose(item["points"].numpy(), pts[v.idx] @ v.rot.T + v.offsets - v.centroid, atol=1e-5)
    g0 = split.a["g_vec"][gids].astype(np.float64)
    root_after = item["grasps"].numpy().astype(np.float64)[:, 58:61] + root[gids]
    np.testing.assert_allclose(root_after, (g0[:, 58:61] + root[gids]) @ v.rot.T - v.centroid, atol=1e-5)
    assert torch.equal(ds[2]["points"], item["points"])  # deterministic per (seed, epoch, index)


def test_resting_views_lie_on_a_stable_face_above_the_table(split):
    from t2g_core.data.dataset import TABLE_CLEARANCE, draw_sensor_view
    from t2g_core.geometry import views

    opts = ViewOptions(num_points=256, rotate=False, partial_prob=1.0, rest_pose_prob=1.0)
    full = split.a["obj_points"][1].astype(np.float64)
    rots, _ = views.stable_rest_rotations(full)
    face_normals = rots.transpose(0, 2, 1) @ np.array([0.0, 0.0, -1.0])  # each pose's face, in the object frame
    for seed in range(5):
        v = draw_sensor_view(full, opts, np.random.default_rng(seed))
        down = v.rot.T @ np.array([0.0, 0.0, -1.0])
        assert np.abs(face_normals @ down - 1.0).min() < 1e-6  # lies on one of its stable faces
        scene = full @ v.rot.T
        assert (scene[v.idx, 2] >= scene[:, 2].min() + TABLE_CLEARANCE - 1e-9).all()  # the table hides its contact


def test_a_larger_hidden_point_removal_radius_keeps_more_of_the_view(split):
    full = split.a["obj_points"][0].astype(np.float64)
    kept = {e: [len(np.unique(draw_view(full, ViewOptions(num_points=4096, partial_prob=1.0, hpr_exponent=e),
                                        np.random.default_rng(s))[0])) for s in range(6)] for e in (1.5, 2.2)}
    assert all(a < b for a, b in zip(kept[1.5], kept[2.2]))
    with pytest.raises(InputError):
        ViewOptions(hpr_exponent=5.0)
