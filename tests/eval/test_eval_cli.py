"""`t2g eval` end to end on a small dataset: JSON schema, markdown, pictures, exit codes."""
import json
import math

import numpy as np
from PIL import Image

from t2g_core.cli import main
from t2g_core.domain.taxonomy import CATEGORIES
from t2g_core.eval import ROWS
from t2g_core.metrics import ROW_KEYS

# One object per split, 2 grasps each (one per part), few steps: every row in well under a minute.
SMALL = ["--objects", "1", "--unseen-objects", "1", "--grasps", "2", "--opt-iterations", "3",
         "--diffusion-steps", "5", "--no-progress"]


def test_quick_preset_writes_json_markdown_and_pictures(eval_data, checkpoints, tmp_path, capsys):
    out = tmp_path / "eval"
    rc = main(["eval", "--data", str(eval_data), "--checkpoints", str(checkpoints), "--preset", "quick", *SMALL,
               "--json", str(out / "eval.json"), "--markdown", str(out / "eval.md"),
               "--picture", str(out / "grid.png")])
    assert rc == 0
    result = json.loads((out / "eval.json").read_text())
    assert result["preset"] == "quick"
    assert list(result["rows"]) == list(ROWS)
    for name, row in result["rows"].items():
        assert list(row) == list(ROW_KEYS), name
        assert isinstance(row["n_grasps"], int)
        for key in ROW_KEYS[:-1]:
            values = list(row[key].values()) if isinstance(row[key], dict) else [row[key]]
            assert all(v is None or (isinstance(v, float) and math.isfinite(v)) for v in values), (name, key)
        if row["n_grasps"]:
            assert row["part_acc_by_part"] and set(row["part_acc_by_part"]) <= {
                f"{c.key}/{p}" for c in CATEGORIES for p in c.parts}, name
    rows, meta = result["rows"], result["meta"]
    # The dataset's own grasps hold the part they were labelled with, by the same contact rule.
    assert rows["Test_GT"]["n_grasps"] == 2 and rows["Test_GT"]["part_acc"] == 100.0
    assert rows["Test_GT"]["answered"] is None  # nothing was requested of the ground truth
    assert rows["Opt_finger_part"] == rows["Ours_template"]
    assert meta["rows"]["Opt_finger_part"] == {"same_as": "Ours_template"}
    assert meta["objects"]["test"] and meta["objects"]["unseen"]
    assert meta["preset_config"]["grasps_per_object"] == 2 and meta["preset_config"]["opt_iterations"] == 3
    if not (checkpoints / "diffusion_add.pt").is_file():
        assert rows["Add_fusion"]["n_grasps"] == 0 and "diffusion_add" in meta["notes"]["Add_fusion"]
    for name in ROWS:
        if name in ("Test_GT", "Add_fusion"):
            continue
        info = meta["rows"][name]
        info = meta["rows"][info["same_as"]] if "same_as" in info else info
        failed = sum(f["grasps"] for f in info["failed_requests"])
        assert info["grasps_requested"] == 2, name
        assert rows[name]["n_grasps"] + failed == 2, name  # every requested grasp is made or reported
        assert rows[name]["answered"] == 100.0 * rows[name]["n_grasps"] / 2, name
        if rows[name]["n_grasps"]:
            assert 0.0 <= rows[name]["part_acc"] <= 100.0 and rows[name]["pd_cm"] >= 0.0
    text = (out / "eval.md").read_text()
    assert "| row | PD (cm)" in text and "Table 2" in text and "Part accuracy per named part" in text
    assert "Simulation displacement per named part" in text
    for name in ROWS:
        assert f"| {name} |" in text
    assert text in capsys.readouterr().out
    for path in meta["pictures"]:
        img = np.asarray(Image.open(path))
        assert img.ndim == 3 and img.std() > 5  # drawn, not blank
    assert (out / "grid_part_acc.png").is_file()


def test_rows_subset_and_json_to_stdout(eval_data, checkpoints, capsys):
    rc = main(["eval", "--data", str(eval_data), "--checkpoints", str(checkpoints), "--rows", "Test_GT",
               "--grasps", "3", "--no-progress", "--json", "-"])
    assert rc == 0
    captured = capsys.readouterr()
    result = json.loads(captured.out)  # stdout holds the JSON only
    assert list(result["rows"]) == ["Test_GT"] and result["rows"]["Test_GT"]["n_grasps"] == 3
    assert result["meta"]["checkpoints"] is None  # the GT row needs no model
    assert "Table 1" in captured.err


def test_bad_input_exits_with_code_2(tmp_path, eval_data, capsys):
    assert main(["eval", "--data", str(tmp_path / "none"), "--no-progress"]) == 2
    assert "t2g data build" in capsys.readouterr().err
    assert main(["eval", "--data", str(eval_data), "--rows", "Ours", "--no-progress"]) == 2
    assert "Ours_template" in capsys.readouterr().err


def test_skip_leaves_out_the_simulations_and_refuses_unknown_metrics(eval_data, checkpoints, capsys):
    rc = main(["eval", "--data", str(eval_data), "--checkpoints", str(checkpoints), "--rows", "Test_GT",
               "--grasps", "2", "--no-progress", "--skip", "sd,gripper", "--json", "-"])
    assert rc == 0
    result = json.loads(capsys.readouterr().out)
    row = result["rows"]["Test_GT"]
    assert row["sd_cm_mean"] is None and row["gripper_valid"] is None and row["gripper_success"] is None
    assert row["part_acc"] == 100.0 and row["pd_cm"] is not None and result["meta"]["skipped"] == ["gripper", "sd"]
    assert main(["eval", "--data", str(eval_data), "--rows", "Test_GT", "--skip", "pd", "--no-progress"]) == 2
    assert "cannot skip ['pd']" in capsys.readouterr().err
