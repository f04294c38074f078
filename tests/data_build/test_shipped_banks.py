"""Every shipped grasp bank matches the code: `t2g data build --preset P` restores it instead of failing."""
from __future__ import annotations

import json

import pytest

from t2g_core.data.bank import BANKS_DIR
from t2g_core.data.object_shard import dataset_build_key
from t2g_core.data.presets import get_preset
from t2g_core.domain.npz_io import load_npz

BANKS = sorted(BANKS_DIR.glob("*.npz"))


@pytest.mark.parametrize("bank", BANKS, ids=[b.stem for b in BANKS])
def test_shipped_bank_was_made_by_this_code(bank):
    a = load_npz(bank)
    meta = json.loads(str(a["manifest"]))
    assert meta["preset"] == bank.stem
    expected = dataset_build_key(get_preset(bank.stem), meta["seed"], meta["hand"])
    assert str(a["build_key"]) == expected, (
        f"{bank.name} is stale: the data code changed since it was made; rebuild it with "
        f"`t2g data build --preset {bank.stem} --out DIR --from-scratch` and `t2g data bank DIR --out {bank}`")


def test_the_tiny_bank_is_shipped():  # the quick evaluation restores from it
    assert "tiny" in [b.stem for b in BANKS]
