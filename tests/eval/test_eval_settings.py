"""`t2g eval --settings fast,paper --split val|test`: rows per settings preset in one run, the split chosen."""
import json

import pytest

from t2g_core.cli import main
from t2g_core.errors import InputError
from t2g_core.eval import markdown, run_eval
from t2g_core.eval.presets import get_preset

SMALL = dict(max_objects=1, max_unseen_objects=1, grasps_per_object=2, opt_iterations=3, diffusion_steps=5,
             picture_objects=0)


def test_both_presets_give_their_own_rows_in_one_run(eval_data, checkpoints, tmp_path):
    path = tmp_path / "eval.json"
    rc = main(["eval", "--data", str(eval_data), "--checkpoints", str(checkpoints), "--rows",
               "Test_GT,Ours_template,Opt_finger_part", "--settings", "fast,paper", "--objects", "1", "--grasps", "2",
               "--opt-iterations", "3", "--diffusion-steps", "5", "--no-progress", "--json", str(path)])
    assert rc == 0
    result = json.loads(path.read_text())
    rows, meta = result["rows"], result["meta"]
    assert set(rows) == {"Test_GT", "Ours_template@fast", "Ours_template@paper", "Opt_finger_part@fast",
                         "Opt_finger_part@paper"}
    assert meta["split"] == "test" and set(meta["settings"]) == {"fast", "paper"}
    assert meta["settings"]["paper"]["eta"] == 1.0 and meta["settings"]["fast"]["eta"] == 0.0
    assert meta["rows"]["Ours_template@paper"]["settings"] == "paper"
    assert meta["rows"]["Opt_finger_part@fast"] == {"same_as": "Ours_template@fast"}
    for name in ("Ours_template@fast", "Ours_template@paper"):
        assert rows[name]["n_grasps"] == 2
    # the two samplers differ (DDIM vs DDPM): not the same grasps
    assert rows["Ours_template@fast"] != rows["Ours_template@paper"]
    text = markdown(result)
    assert "| Ours_template@fast |" in text and "| Ours_template@paper |" in text


def test_one_preset_keeps_the_row_names_and_val_reads_the_val_split(eval_data, checkpoints):
    cfg = get_preset("quick").with_overrides(**SMALL)
    res = run_eval(eval_data, preset=cfg, rows=("Ours_template",), checkpoints=checkpoints, split="val",
                   settings=("paper",), progress=False)
    assert list(res.rows) == ["Ours_template"]
    assert res.meta["split"] == "val" and list(res.meta["settings"]) == ["paper"]
    # this dataset has no val objects: the row says so instead of reading the test objects
    assert res.meta["objects"]["test"] == [] and res.rows["Ours_template"]["n_grasps"] == 0
    with pytest.raises(InputError, match="split"):
        run_eval(eval_data, preset=cfg, rows=("Ours_template",), checkpoints=checkpoints, split="unseen")
    with pytest.raises(InputError, match="turbo"):
        run_eval(eval_data, preset=cfg, rows=("Ours_template",), checkpoints=checkpoints, settings=("turbo",))


def test_no_top_up_runs_the_model_rows_without_a_second_round(eval_data, checkpoints, capsys):
    args = ["eval", "--data", str(eval_data), "--checkpoints", str(checkpoints), "--rows", "Ours_template",
            "--objects", "1", "--grasps", "12", "--opt-iterations", "3", "--diffusion-steps", "5",
            "--candidates-per-grasp", "1", "--skip", "sd,gripper", "--no-progress", "--json", "-"]
    runs = {}
    for name, extra in (("default", []), ("off", ["--no-top-up"])):
        assert main(args + extra) == 0
        runs[name] = json.loads(capsys.readouterr().out)
    assert runs["default"]["meta"]["preset_config"]["top_up"] is None  # the pipeline's own setting: on
    assert runs["off"]["meta"]["preset_config"]["top_up"] is False
    stages = {k: v["stage_s"] for k, v in ((n, r["meta"]["rows"]["Ours_template"]) for n, r in runs.items())}
    # 12 rough grasps (3 iterations, one candidate each): some request finds too few on its part
    assert "top_up" in stages["default"] and "top_up" not in stages["off"]


def test_dorsal_weight_reaches_the_model_rows_and_bad_ones_are_refused(eval_data, checkpoints, capsys):
    args = ["eval", "--data", str(eval_data), "--checkpoints", str(checkpoints), "--rows", "Ours_template",
            "--objects", "1", "--grasps", "4", "--opt-iterations", "5", "--diffusion-steps", "5",
            "--candidates-per-grasp", "1", "--skip", "sd,gripper", "--no-progress", "--json", "-"]
    runs = {}
    for name, extra in (("default", []), ("on", ["--dorsal-weight", "300"])):
        assert main(args + extra) == 0
        runs[name] = json.loads(capsys.readouterr().out)
    assert runs["default"]["meta"]["preset_config"]["dorsal_weight"] is None  # the preset's: off
    assert runs["on"]["meta"]["preset_config"]["dorsal_weight"] == 300.0
    assert runs["on"]["rows"]["Ours_template"]["pd_cm"] != runs["default"]["rows"]["Ours_template"]["pd_cm"]
    assert main(args + ["--dorsal-weight", "-1"]) == 2 and "dorsal_weight" in capsys.readouterr().err
