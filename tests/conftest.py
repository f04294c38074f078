"""Fixtures shared by several test areas."""
from __future__ import annotations

import contextlib
import json
import os
from pathlib import Path

import pytest
from filelock import FileLock

from t2g_core.errors import InputError
from t2g_core.pipeline.checkpoints import FILES, checkpoint_dir

DOMAINS_PER_WORKER = 60


def pytest_configure(config):
    """ROS domain ids for this test process: parallel workers (pytest-xdist ``gwN``) get disjoint ranges,
    read by the process graphs of the ROS and bag tests (``T2G_TEST_ROS_DOMAINS``, "lo:hi")."""
    worker = os.environ.get("PYTEST_XDIST_WORKER", "gw0")
    index = int(worker[2:]) if worker[2:].isdigit() else 0
    lo = 20 + DOMAINS_PER_WORKER * (index % 3)
    os.environ["T2G_TEST_ROS_DOMAINS"] = f"{lo}:{lo + DOMAINS_PER_WORKER - 1}"


@pytest.fixture(scope="session")
def checkpoints():
    """The trained models' folder ($T2G_CHECKPOINT_DIR or the shipped ones); tests skip without them."""
    try:
        folder = checkpoint_dir()
    except InputError as exc:
        pytest.skip(str(exc))
    missing = [FILES[k] for k in ("diffusion", "segnet", "vae") if not (folder / FILES[k]).is_file()]
    if missing:
        pytest.skip(f"checkpoints {missing} missing in {folder}")
    return folder


@pytest.fixture(scope="session")
def build_once(tmp_path_factory):
    """``build_once(preset, seed) -> (folder, manifest)``: the dataset of a build preset, built once
    per test run. Parallel workers (pytest-xdist) share it under their common base directory (the
    first one builds it), so tests read such a folder and never write into it."""
    from t2g_core.data.build import build_dataset

    base = tmp_path_factory.getbasetemp()
    root = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base  # parent: this run's, shared

    def build(preset, seed: int) -> tuple[Path, dict]:
        out = root / f"built-{preset.name}-{seed}"
        with FileLock(f"{out}.lock"):
            if not (out / "manifest.json").is_file():
                build_dataset(preset, out, workers=0, seed=seed, progress=False)
        return out, json.loads((out / "manifest.json").read_text())

    return build


def _pid_alive(pid: int) -> bool:
    """Whether a process with this id exists (an unreaped zombie counts as alive)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


@pytest.fixture(scope="session")
def pid_alive():
    """``pid_alive(pid) -> bool``, for tests that check child processes are gone."""
    return _pid_alive


class Served:
    """What a module's tests share (e.g. node processes and a probe), started by ``start`` (a context
    manager factory) on first use; a test that stops it calls ``discard``, and the next use starts it
    again, so the module passes in any test order."""

    def __init__(self, start):
        self._start = start
        self._stack: contextlib.ExitStack | None = None
        self._value = None

    def get(self):
        if self._stack is None:
            stack = contextlib.ExitStack()
            self._value = stack.enter_context(self._start())
            self._stack = stack
        return self._value

    def discard(self) -> None:
        if self._stack is not None:
            stack, self._stack, self._value = self._stack, None, None
            stack.close()


@pytest.fixture(scope="session")
def restartable():
    """``Served``: what a module's tests share, restarted after a test that stops it."""
    return Served
