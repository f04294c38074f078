"""Atomic file writes (npz files, checkpoints, manifests, logs): whole or not at all."""
from __future__ import annotations

import pytest

from t2g_core.domain.atomic_file import atomic_path


def test_an_atomic_write_that_fails_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "sub" / "a.json"
    with atomic_path(target) as tmp:
        tmp.write_text("old")
    assert target.read_text() == "old"
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            tmp.write_text("half")
            raise RuntimeError("killed mid-write")
    assert target.read_text() == "old" and [p.name for p in target.parent.iterdir()] == ["a.json"]
