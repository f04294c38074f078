import json

import numpy as np
import pytest

from t2g_core import InputError
from t2g_core.metrics import ROW_KEYS, summarise


def test_row_from_per_grasp_arrays():
    rng = np.random.default_rng(0)
    sd = rng.uniform(0, 5, 30)
    row = summarise(
        pd_cm=np.full(30, 0.2),
        siv_cm3=np.arange(30.0),
        sd_cm=sd,
        joints=rng.normal(size=(30, 21, 3)),
        pred_parts=np.r_[np.zeros(15), np.ones(15)],
        target_parts=np.zeros(30),
        in_contact=np.r_[np.ones(27, bool), np.zeros(3, bool)],
    )
    assert tuple(row) == ROW_KEYS
    assert row["pd_cm"] == pytest.approx(0.2) and row["siv_cm3"] == pytest.approx(14.5)
    assert row["sd_cm_mean"] == pytest.approx(sd.mean()) and row["sd_cm_std"] == pytest.approx(sd.std())
    assert 0 < row["entropy"] <= np.log(20) + 1e-9 and row["cluster_size_cm"] > 0
    assert row["part_acc"] == pytest.approx(50.0) and row["contact_ratio"] == pytest.approx(90.0)
    assert row["n_grasps"] == 30
    json.dumps(row)


def test_missing_metrics_are_none():
    row = summarise(sd_cm=[1.0, 3.0])
    assert row["sd_cm_mean"] == 2.0 and row["sd_cm_std"] == 1.0 and row["n_grasps"] == 2
    assert all(row[k] is None for k in ROW_KEYS if k not in ("sd_cm_mean", "sd_cm_std", "n_grasps"))
    assert row["sd_cm_by_part"] is None  # no part keys


def test_inconsistent_inputs_are_refused():
    with pytest.raises(InputError, match="length"):
        summarise(pd_cm=[0.1, 0.2], siv_cm3=[1.0])
    with pytest.raises(InputError, match="together"):
        summarise(pred_parts=[1])


def test_per_object_diversity_part_accuracy_per_part_and_answered_share():
    rng = np.random.default_rng(1)
    # Object "a": 5 copies each of two grasps; object "b": 10 copies of one grasp.
    base = rng.normal(size=(2, 21, 3))
    a = np.repeat(base, 5, axis=0)
    b = np.repeat(base[:1] + 5.0, 10, axis=0)
    row = summarise(
        joints=np.concatenate([a, b]),
        object_ids=np.array(["a"] * 10 + ["b"] * 10),
        pred_parts=np.r_[np.zeros(10), np.ones(5), np.zeros(5)],
        target_parts=np.r_[np.zeros(10), np.ones(10)],
        part_keys=np.array(["mug/body"] * 10 + ["mug/handle"] * 10),
        sd_cm=np.r_[np.full(10, 0.5), np.full(10, 4.0)],
        requested=25,
    )
    assert row["sd_cm_by_part"] == {"mug/body": 0.5, "mug/handle": 4.0}
    # a: two clusters of five (ln 2); b: one distinct grasp (entropy 0): mean ln 2 / 2.
    assert row["entropy_per_object"] == pytest.approx(np.log(2) / 2, abs=1e-6)
    assert row["cluster_size_per_object_cm"] == pytest.approx(0.0, abs=1e-9)
    assert row["entropy"] > row["entropy_per_object"]  # pooled clusters separate the objects
    assert row["part_acc_by_part"] == {"mug/body": 100.0, "mug/handle": 50.0}
    assert row["part_acc"] == pytest.approx(75.0)
    assert row["answered"] == pytest.approx(80.0)
    json.dumps(row)


def test_per_object_labels_must_cover_every_grasp():
    with pytest.raises(InputError, match="length"):
        summarise(joints=np.zeros((3, 21, 3)), object_ids=np.array(["a", "b"]))


def test_palmar_contact_counts_grasps_touching_mostly_with_the_palmar_side():
    # shares of contact skin on the palmar side; NaN: no contact (not palmar)
    row = summarise(palmar_share=[1.0, 0.95, 0.9, 0.89, 0.2, np.nan, 0.0, 1.0])
    assert row["palmar_contact"] == pytest.approx(50.0)
    assert summarise(pd_cm=[0.1])["palmar_contact"] is None
