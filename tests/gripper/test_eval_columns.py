"""gripper_valid and gripper_success in a t2g eval row and its markdown table."""
import numpy as np
import pytest

from t2g_core.eval.report import table
from t2g_core.metrics import summarise


def test_row_percentages_of_all_grasps():
    row = summarise(gripper_valid=np.array([1, 1, 0, 1], bool), gripper_held=np.array([1, 0, 0, 1], bool))
    assert row["gripper_valid"] == pytest.approx(75.0)
    assert row["gripper_success"] == pytest.approx(50.0)  # valid and held, of all grasps
    assert row["n_grasps"] == 4
    assert summarise(pd_cm=np.ones(3))["gripper_success"] is None


def test_table_has_the_gripper_columns():
    row = summarise(pd_cm=np.ones(2), gripper_valid=np.array([1, 0], bool), gripper_held=np.array([1, 0], bool))
    text = table({"Ours_template": row}, ("Ours_template",))
    header, _, line = text.splitlines()
    assert "gripper valid (%)" in header and "gripper success (%)" in header
    assert "| 50.0 | 50.0 |" in line


def test_table_lists_a_variant_once_when_it_is_named_too():
    rows = {"Ours_template": summarise(pd_cm=np.ones(2)), "Ours_template@paper": summarise(pd_cm=np.ones(2))}
    text = table(rows, ("Ours_template", "Ours_template@paper"))
    names = [line.split("|")[1].strip() for line in text.splitlines()[2:]]
    assert names == ["Ours_template", "Ours_template@paper"]
