"""Fixtures shared by several test areas."""
from __future__ import annotations

import os

import pytest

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
