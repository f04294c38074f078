"""Which dataset `t2g eval` reads: the one named, else the preset's own, built there on first use."""
from __future__ import annotations

import pytest

from t2g_core.data import presets as data_presets
from t2g_core.data.presets import BuildPreset
from t2g_core.errors import InputError
from t2g_core.eval import get_preset
from t2g_core.eval.data import preset_data_dir
from t2g_core.eval.presets import EvalPreset

# Objects only: builds in about a second, and has the test split the eval reads.
OBJECTS_ONLY = BuildPreset("eval_data_test", ("mug",), (), {"test": 1}, grasps_per_part=0)


@pytest.fixture
def preset(monkeypatch, tmp_path):
    monkeypatch.delenv("T2G_DATA", raising=False)
    monkeypatch.setitem(data_presets.PRESETS, OBJECTS_ONLY.name, OBJECTS_ONLY)
    return EvalPreset("t", data_dir=str(tmp_path / "cache" / "auto"), data_build=OBJECTS_ONLY.name)


def test_the_quick_preset_builds_the_tiny_data_preset_under_data_cache():
    quick, full = get_preset("quick"), get_preset("full")
    assert (quick.data_dir, quick.data_build) == ("data_cache/tiny", "tiny")
    assert quick.data_build in data_presets.PRESETS
    assert (full.data_dir, full.data_build) == ("data_cache/default", None)


def test_a_missing_preset_dataset_is_built_once_and_said_where(preset, tmp_path, capsys):
    folder = preset_data_dir(preset, progress=False)
    assert folder == tmp_path / "cache" / "auto" and (folder / "test.npz").is_file()
    err = capsys.readouterr().err
    assert f"no dataset at {folder}" in err and f"t2g data build --preset {OBJECTS_ONLY.name} --out {folder}" in err
    stamp = (folder / "test.npz").stat().st_mtime_ns
    assert preset_data_dir(preset, progress=False) == folder
    assert (folder / "test.npz").stat().st_mtime_ns == stamp and capsys.readouterr().err == ""


def test_a_named_dataset_wins_and_is_never_built(preset, tmp_path, monkeypatch):
    with pytest.raises(InputError, match="no built dataset"):
        preset_data_dir(preset, tmp_path / "nothing", progress=False)
    monkeypatch.setenv("T2G_DATA", str(tmp_path / "env"))
    with pytest.raises(InputError, match="no built dataset"):
        preset_data_dir(preset, progress=False)
    assert not (tmp_path / "cache").exists()


def test_a_preset_without_a_build_asks_for_one(monkeypatch, tmp_path):
    monkeypatch.delenv("T2G_DATA", raising=False)
    with pytest.raises(InputError, match="t2g data build"):
        preset_data_dir(EvalPreset("t", data_dir=str(tmp_path / "none")), progress=False)


def test_a_preset_may_be_named(monkeypatch, tmp_path):
    monkeypatch.setenv("T2G_DATA", str(tmp_path / "env"))
    with pytest.raises(InputError, match="no built dataset"):
        preset_data_dir("quick", progress=False)
    with pytest.raises(InputError, match="unknown eval preset"):
        preset_data_dir("slow", progress=False)
