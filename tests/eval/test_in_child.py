"""Computations in a forked child: the same numbers as in process, errors carried back."""
from __future__ import annotations

import os
import time

import numpy as np
import pytest
import trimesh

from t2g_core.eval import in_child
from t2g_core.eval.in_child import call_in_child
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.metrics import ObjectCache, simulation_displacement_cm


def test_the_child_computes_what_the_parent_would_and_is_another_process():
    grid = np.arange(12.0).reshape(3, 4)
    out = call_in_child(lambda a, scale=1.0: np.stack([a * scale, np.full_like(a, os.getpid())]), grid, scale=0.5)
    np.testing.assert_array_equal(out[0], grid * 0.5)
    assert out.shape == (2, 3, 4) and out.dtype == np.float64
    assert (out[1] != os.getpid()).all()  # computed in the child, not here


def test_errors_and_deaths_in_the_child_reach_the_parent():
    def bad():
        raise ValueError("no such part 'lid'")

    with pytest.raises(RuntimeError, match="no such part 'lid'"):
        call_in_child(bad)
    with pytest.raises(RuntimeError, match="without an answer"):
        call_in_child(os._exit, 3)


def test_scalars_keep_their_shape_and_a_stuck_child_is_replaced_by_the_parent(monkeypatch):
    assert call_in_child(lambda: 2.5).shape == ()
    parent = os.getpid()

    def stuck_in_child():
        if os.getpid() != parent:
            time.sleep(30)  # as a child would, waiting on a lock held at the fork
        return np.arange(3.0)

    monkeypatch.setattr(in_child, "CHILD_TIMEOUT_S", 0.5)
    with pytest.warns(RuntimeWarning, match="computed here instead"):
        np.testing.assert_array_equal(call_in_child(stuck_in_child), [0.0, 1.0, 2.0])


def test_a_daemon_process_computes_in_itself():
    parent = os.getpid()

    def pid_in_daemon() -> float:
        return call_in_child(os.getpid)  # a daemon may not start children: computed in the daemon itself

    out = call_in_child(pid_in_daemon)  # call_in_child's own child is a daemon
    assert out != parent


def test_simulation_displacement_in_a_child_equals_the_metric_here():
    box = trimesh.creation.box((0.06, 0.06, 0.04))
    obj = PartMesh(np.asarray(box.vertices), np.asarray(box.faces), np.zeros(len(box.faces), np.int64), ("body",))
    slab = trimesh.creation.box((0.02, 0.08, 0.06))
    faces = np.concatenate([slab.faces, slab.faces + len(slab.vertices)])
    hands = np.stack([np.concatenate([slab.vertices + [-0.04 + g, 0, 0], slab.vertices + [0.04 - g, 0, 0]])
                      for g in (0.002, -0.01)])  # clamped, and 1 cm away on both sides
    with ObjectCache() as cache:
        here = simulation_displacement_cm(hands, faces, obj, vhacd_resolution=20_000, cache=cache)
        there = call_in_child(simulation_displacement_cm, hands, faces, obj, vhacd_resolution=20_000, cache=cache)
    np.testing.assert_array_equal(there, here)
    assert here[0] < 1.0 < here[1]
