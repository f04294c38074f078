"""Builds are deterministic, resumable and described by their manifest; the CLI wraps them."""
from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from t2g_core.cli import main
from t2g_core.data.bank import export_bank
from t2g_core.data.build import build_dataset
from t2g_core.data.object_shard import build_object
from t2g_core.data.plan import job_rng, plan_jobs
from t2g_core.data.grasps.scene import hand_kit
from t2g_core.domain.npz_io import load_npz, sha256_files
from t2g_core.domain.schema import SPLITS
from t2g_core.data.shards import load_shard, shard_is_current, shard_path
from t2g_core.errors import InputError


def test_plan_and_job_randomness_depend_only_on_identity(small_preset):
    jobs = plan_jobs(small_preset)
    assert [j.obj_id for j in jobs] == ["mug-train-000", "mug-val-000"]
    a, b = job_rng(3, jobs[0]).random(4), job_rng(3, jobs[0]).random(4)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, job_rng(4, jobs[0]).random(4))
    assert not np.array_equal(a, job_rng(3, jobs[1]).random(4))


def test_rebuilding_an_object_gives_the_same_shard(built, small_preset, hand):
    out, manifest = built
    job = plan_jobs(small_preset)[0]
    stored = load_shard(shard_path(out, job.obj_id))
    again = build_object(hand_kit(hand), job, small_preset, 3, manifest["build_key"])
    for name in ("vec", "part", "intended", "types", "points", "labels", "vertices", "counts"):
        assert np.array_equal(getattr(again, name), getattr(stored, name)), name


def test_worker_processes_replaced_after_each_object_build_the_same_shards(built, small_preset, tmp_path,
                                                                          monkeypatch):
    from t2g_core.data import build

    out, manifest = built
    monkeypatch.setattr(build, "OBJECTS_PER_WORKER", 1)  # every object in a fresh worker process
    again = build_dataset(small_preset, tmp_path, workers=2, seed=3, progress=False)
    assert again["build_key"] == manifest["build_key"] and again["hash"] == manifest["hash"]
    for job in plan_jobs(small_preset):
        a, b = load_shard(shard_path(out, job.obj_id)), load_shard(shard_path(tmp_path, job.obj_id))
        assert np.array_equal(a.vec, b.vec) and np.array_equal(a.points, b.points), job.obj_id


def test_interrupted_build_resumes_and_matches(built, small_preset, tmp_path):
    out, manifest = built
    first = plan_jobs(small_preset)[0]
    (tmp_path / "shards").mkdir()
    shutil.copy(shard_path(out, first.obj_id), shard_path(tmp_path, first.obj_id))  # as if stopped after one
    before = shard_path(tmp_path, first.obj_id).stat().st_mtime_ns
    resumed = build_dataset(small_preset, tmp_path, workers=0, seed=3, progress=False)
    assert resumed["timing"]["objects_built"] == 1
    assert shard_path(tmp_path, first.obj_id).stat().st_mtime_ns == before  # not built again
    assert resumed["hash"] == manifest["hash"]  # byte-identical split files
    again = build_dataset(small_preset, tmp_path, workers=0, seed=3, progress=False)
    assert again["timing"]["objects_built"] == 0 and again["hash"] == manifest["hash"]


def test_shards_of_another_build_key_are_not_reused(built):
    out, manifest = built
    path = shard_path(out, "mug-train-000")
    assert shard_is_current(path, manifest["build_key"])
    assert not shard_is_current(path, "another-key")
    assert not shard_is_current(out / "shards" / "missing.npz", manifest["build_key"])


def test_manifest_describes_the_data(built, small_preset):
    out, manifest = built
    assert manifest["preset"] == small_preset.name and manifest["seed"] == 3 and manifest["hand"] == "openhand"
    assert manifest["hash"] == sha256_files([out / f"{s}.npz" for s in SPLITS])
    assert set(manifest["versions"]) >= {"t2g_core", "torch", "numpy", "trimesh"}
    for split in SPLITS:
        d = load_npz(out / f"{split}.npz")
        c = manifest["counts"][split]
        assert c["objects"] == len(d["obj_ids"]) and c["grasps"] == len(d["g_vec"])
        for cat, info in c["categories"].items():
            assert sum(info["parts"].values()) == info["grasps"]
    q = manifest["quality"]
    kept = sum(c["grasps"] for c in manifest["counts"].values())
    assert q["funnel"]["candidates"] >= kept == q["funnel"]["simulation"]
    assert 0 < q["acceptance_rate_pct"] <= 100 and 0 <= q["pd_cm_median"] <= 0.5 and q["sd_cm_median"] <= 2.0
    assert q["labeller_agreement_pct"] > 0
    assert "overall" in q["diversity_entropy"] and "mug" in q["diversity_entropy"]
    assert manifest["timing"]["wall_time_s"] > 0


def test_bad_build_arguments_raise_input_errors(small_preset, tmp_path):
    from t2g_core.data.presets import get_preset

    with pytest.raises(InputError, match="preset"):
        get_preset("huge")
    with pytest.raises(InputError, match="workers"):
        build_dataset(small_preset, tmp_path, workers=-1)
    with pytest.raises(InputError, match="MANO"):
        build_dataset(small_preset, tmp_path, hand="mano", mano_path=str(tmp_path / "nope.pkl"))


def test_show_writes_a_picture(built, tmp_path, capsys):
    from PIL import Image

    out, _ = built
    png = tmp_path / "grasps.png"
    assert main(["data", "show", str(out), "--out", str(png), "--per-part", "1"]) == 0
    img = Image.open(png)
    assert img.size[0] > 200 and img.size[1] > 150
    assert np.asarray(img.convert("L")).std() > 5  # not blank
    assert main(["data", "show", str(tmp_path / "none"), "--out", str(png)]) == 2
    assert "build the dataset first" in capsys.readouterr().err


def test_stats_count_what_was_built(built, tmp_path, capsys):
    out, manifest = built
    assert main(["data", "stats", str(out), "--json", "-"]) == 0
    stats = json.loads(capsys.readouterr().out)
    kept = sum(c["grasps"] for c in manifest["counts"].values())
    assert stats["objects"] == 2 and stats["objects_per_split"] == {"train": 1, "val": 1}
    assert stats["grasps"] == kept and stats["quota"] == 2
    mug = stats["categories"]["mug"]
    assert sum(p["grasps"] for p in mug["parts"].values()) == mug["grasps"] == kept
    assert sum(mug["families"].values()) == 2 and "unknown" not in mug["families"]
    for part in mug["parts"].values():
        assert (part["instances_short"] > 0) == (part["min_per_object"] < 2)
        if part["grasps"]:
            assert 0 <= part["pd_cm_median"] <= 0.5 and part["palmar_share_median"] >= 0.9
    assert stats["core_seconds_per_grasp"] == pytest.approx(stats["build_core_seconds"] / kept)
    assert main(["data", "stats", str(out)]) == 0
    table = capsys.readouterr().out
    assert "mug" in table and "handle" in table and f"{kept} grasps" in table
    assert main(["data", "stats", str(tmp_path)]) == 2
    assert "no shards" in capsys.readouterr().err


def test_a_bank_restores_the_build_without_synthesis(built, small_preset, tmp_path, capsys):
    out, manifest = built
    bank = tmp_path / "bank.npz"
    assert main(["data", "bank", str(out), "--out", str(bank)]) == 0
    assert "2 objects" in capsys.readouterr().out
    restored = build_dataset(small_preset, tmp_path / "restored", workers=0, seed=3, progress=False, bank=bank)
    assert restored["timing"]["objects_restored_from_bank"] == 2 and restored["timing"]["objects_built"] == 0
    assert restored["hash"] == manifest["hash"]  # byte-identical split files
    assert restored["quality"]["funnel"] == manifest["quality"]["funnel"]
    for job in plan_jobs(small_preset):
        a, b = load_shard(shard_path(out, job.obj_id)), load_shard(shard_path(tmp_path / "restored", job.obj_id))
        assert np.array_equal(a.points, b.points) and np.array_equal(a.vec, b.vec) and a.family == b.family
        assert np.allclose(a.joints, b.joints, atol=1e-6) and np.array_equal(a.sd_cm, b.sd_cm)
    # a partial bank restores what it holds; the build makes the rest
    first = plan_jobs(small_preset)[0]
    partial_dir = tmp_path / "partial"
    (partial_dir / "shards").mkdir(parents=True)
    shutil.copy(shard_path(out, first.obj_id), shard_path(partial_dir, first.obj_id))
    # an interrupted build has no manifest yet: the export asks for its preset and checks it
    assert main(["data", "bank", str(partial_dir), "--out", str(tmp_path / "partial.npz")]) == 2
    assert "--preset" in capsys.readouterr().err
    with pytest.raises(InputError, match="not built with preset"):
        export_bank(partial_dir, tmp_path / "partial.npz", small_preset, seed=4)
    assert export_bank(partial_dir, tmp_path / "partial.npz", small_preset, seed=3)["objects"] == 1
    again = build_dataset(small_preset, tmp_path / "resumed", workers=0, seed=3, progress=False,
                          bank=tmp_path / "partial.npz")
    assert again["timing"]["objects_restored_from_bank"] == 1 and again["timing"]["objects_built"] == 1
    assert again["hash"] == manifest["hash"]
    # another seed is another build: the bank does not apply
    with pytest.raises(InputError, match="build key"):
        build_dataset(small_preset, tmp_path / "other", workers=0, seed=4, progress=False, bank=bank)
