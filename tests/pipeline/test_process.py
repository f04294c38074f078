"""Text2GraspProcess: the pipeline in a child process gives the in-process answers, passes bad
input back as InputError, and survives its child being killed."""
from __future__ import annotations

import os
import signal
import threading
import time

import numpy as np
import pytest

from t2g_core.errors import InputError
from t2g_core.pipeline.process import InferenceProcessError, ProcessSpec, Text2GraspProcess

FAST = {"diffusion_steps": 6, "opt_iterations": 4}
PROMPT = "grasp the handle of the mug"


@pytest.fixture(scope="module")
def served(restartable):
    """One child process for the module; the closing test ends it, and a later test starts another."""
    process = restartable(Text2GraspProcess)
    yield process
    process.discard()


@pytest.fixture
def remote(served):
    return served.get()


def test_same_grasps_as_in_process(remote, pipe, mug_cloud):
    a = remote.synthesize(mug_cloud, PROMPT, 3, seed=5, **FAST)
    b = pipe.synthesize(mug_cloud, PROMPT, 3, seed=5, **FAST)
    assert a.part == b.part == "handle" and a.category == "mug"
    np.testing.assert_allclose(a.pose, b.pose, atol=1e-5)
    np.testing.assert_allclose(a.vertices, b.vertices, atol=1e-6)
    assert remote.pid != os.getpid()


def test_bad_input_comes_back_as_input_error(remote, mug_cloud):
    with pytest.raises(InputError, match="empty"):
        remote.synthesize(np.zeros((0, 3)), PROMPT, 2, seed=0, **FAST)
    with pytest.raises(InputError, match="num_grasps"):
        remote.synthesize(mug_cloud, PROMPT, 0)
    assert len(remote.synthesize(mug_cloud, PROMPT, 2, seed=0, **FAST)) == 2  # still serving


def test_a_killed_child_fails_the_call_in_hand_and_restarts(remote, mug_cloud, pid_alive):
    first = remote.pid
    errors: list[BaseException] = []

    def call() -> None:
        try:  # long enough to be killed while it runs
            remote.synthesize(mug_cloud, PROMPT, 20, seed=0, diffusion_steps=100, opt_iterations=400)
        except BaseException as exc:  # noqa: BLE001 - the test inspects it
            errors.append(exc)

    worker = threading.Thread(target=call)
    worker.start()
    time.sleep(0.5)
    os.kill(first, signal.SIGKILL)
    worker.join(60)
    assert len(errors) == 1 and isinstance(errors[0], InferenceProcessError), errors
    assert "died during the request" in str(errors[0])
    res = remote.synthesize(mug_cloud, PROMPT, 2, seed=0, **FAST)
    assert len(res) == 2 and remote.pid not in (None, first) and not pid_alive(first)


def test_a_bad_setup_raises_input_error_from_the_child(tmp_path, monkeypatch):
    monkeypatch.delenv("T2G_MANO_PATH", raising=False)
    monkeypatch.delenv("MANO_MODEL_DIR", raising=False)
    with pytest.raises(InputError, match="MANO"):
        Text2GraspProcess(ProcessSpec(hand="mano", mano_path=str(tmp_path / "missing" / "MANO_RIGHT.pkl")))


def test_closed_process_refuses_calls(served, mug_cloud, pid_alive):
    proc = served.get()
    try:
        pid = proc.pid
        proc.close()
        assert proc.pid is None and not pid_alive(pid)
        with pytest.raises(InferenceProcessError, match="closed"):
            proc.synthesize(mug_cloud, PROMPT, 2)
    finally:
        served.discard()


def test_the_pipe_asks_for_large_socket_buffers():
    import multiprocessing as mp
    import socket
    from pathlib import Path

    from t2g_core.pipeline.process import PIPE_BUFFER_BYTES, _widen_buffers

    a, b = mp.get_context("spawn").Pipe()

    def sndbuf() -> int:
        sock = socket.socket(fileno=os.dup(a.fileno()))
        with sock:
            return sock.getsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF)

    before = sndbuf()
    _widen_buffers(a)
    cap = Path("/proc/sys/net/core/wmem_max")
    allowed = min(PIPE_BUFFER_BYTES, int(cap.read_text())) if cap.exists() else before
    assert sndbuf() >= max(before, allowed)
    a.send(np.zeros(10_000))  # the connection still works (80 kB: fits any default buffer unread)
    assert b.recv().shape == (10_000,)
    a.close(), b.close()
