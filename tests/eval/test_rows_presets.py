"""Row and column names of `t2g eval` as INTERFACES.md fixes them; presets and row parsing."""
import pytest

from t2g_core.errors import InputError
from t2g_core.eval import PRESETS, ROW_SPECS, ROWS, TABLES, get_preset, parse_rows
from t2g_core.eval.measure import null_row, row_of
from t2g_core.metrics import ROW_KEYS

# The contract (INTERFACES.md, "JSON of t2g eval").
CONTRACT_ROWS = {"Test_GT", "Ours_template", "Ours_personalised", "Base_VAE", "Base_diffusion", "Add_fusion",
                 "Opt_global", "Opt_finger", "Opt_finger_part", "Ours_unseen", "Ours_rotated", "Ours_partial",
                 "Ours_personalised_raw"}
CONTRACT_COLUMNS = ["pd_cm", "siv_cm3", "sd_cm_mean", "sd_cm_std", "sd_cm_by_part", "entropy", "entropy_seed_mean",
                    "entropy_seed_std", "cluster_size_cm", "entropy_per_object", "cluster_size_per_object_cm",
                    "part_acc", "part_acc_by_part", "answered", "contact_ratio", "palmar_contact", "gripper_valid", "gripper_success", "n_grasps"]


def test_rows_and_columns_match_the_contract():
    assert set(ROWS) == CONTRACT_ROWS and len(ROWS) == len(CONTRACT_ROWS)
    assert list(null_row()) == CONTRACT_COLUMNS == list(ROW_KEYS)
    assert row_of(None) == null_row()


def test_tables_show_every_row():
    shown = {r for _, names in TABLES for r in names}
    assert shown == set(ROWS)


def test_row_recipes_follow_the_paper():
    assert ROW_SPECS["Test_GT"].source == "gt"
    assert ROW_SPECS["Base_VAE"].generator == "vae" and ROW_SPECS["Base_VAE"].opt_mode == "none"
    assert ROW_SPECS["Add_fusion"].generator == "diffusion_add"
    assert ROW_SPECS["Ours_personalised"].prompts == "free" and ROW_SPECS["Ours_personalised_raw"].prompts == "free"
    assert not ROW_SPECS["Ours_personalised_raw"].canonical_prompts
    assert ROW_SPECS["Ours_unseen"].split == "unseen"
    assert ROW_SPECS["Opt_finger_part"] == ROW_SPECS["Ours_template"]
    modes = {ROW_SPECS[r].opt_mode for r in ("Opt_global", "Opt_finger", "Base_diffusion")}
    assert modes == {"global", "finger", "none"}


def test_parse_rows_keeps_table_order_and_rejects_unknown():
    assert parse_rows(None) == ROWS
    assert parse_rows("Ours_partial, Test_GT") == ("Test_GT", "Ours_partial")
    with pytest.raises(InputError, match="Ours_template"):
        parse_rows("Ours,Test_GT")


def test_presets():
    assert set(PRESETS) == {"quick", "full"}
    full, quick = get_preset("full"), get_preset("quick")
    assert full.max_objects is None and full.grasps_per_object == 20 and full.rows == ROWS
    assert quick.max_objects is not None and quick.grasps_per_object < full.grasps_per_object
    assert quick.with_overrides(grasps_per_object=3, max_objects=None).grasps_per_object == 3
    with pytest.raises(InputError):
        get_preset("medium")
    with pytest.raises(InputError):
        quick.with_overrides(grasps_per_object=0)
    assert quick.guidance is None and quick.with_overrides(guidance=2.0).guidance == 2.0
    assert quick.candidates_per_grasp is None and quick.with_overrides(candidates_per_grasp=3).candidates_per_grasp == 3
    with pytest.raises(InputError, match="candidates_per_grasp"):
        quick.with_overrides(candidates_per_grasp=0)
    with pytest.raises(InputError, match="guidance"):
        quick.with_overrides(guidance=-1.0)
