"""The pipeline in a child process, for hosts whose own threads must stay responsive.

Inference holds Python's GIL for long stretches (many small torch ops), so in
the same process it makes every other thread late, a ROS executor's callbacks
among them. Here the
models live in a child process started with ``spawn`` (never ``fork`` a
process that runs DDS threads) at a lower CPU priority, so the host's threads
keep both the GIL and the CPU when they need them.

The parent and child talk over a ``multiprocessing`` pipe; both ends are this
code, so nothing untrusted is unpickled. A child that dies (killed, out of
memory) fails the request in hand with :class:`InferenceProcessError` and is
started again for the next one. The child also exits when the parent does.
"""
from __future__ import annotations

import multiprocessing as mp
import os
import socket
import threading
import time
import traceback
from dataclasses import dataclass
from typing import Any

from numpy.typing import ArrayLike

from t2g_core.errors import InputError
from t2g_core.grasp_set import GraspSet
from t2g_core.pipeline.memory import release_free_memory
from t2g_core.pipeline.text2grasp import PipelineConfig

#: CPU priority of the child (``nice`` increment): the host's threads win the CPU when they want it.
CHILD_NICENESS = 10
#: Socket buffer per direction (bytes) asked for on the pipe: a request's cloud and its grasps (about
#: 1 MB each) then cross in one piece rather than in a dozen wake-ups of each side. The kernel caps
#: it (net.core.wmem_max / rmem_max) for unprivileged processes.
PIPE_BUFFER_BYTES = 4 << 20
START_TIMEOUT_S = 300.0


class InferenceProcessError(RuntimeError):
    """The inference process died or could not start; the message says why."""


@dataclass(frozen=True)
class ProcessSpec:
    """What the child loads: the arguments of ``Text2Grasp.from_pretrained``."""

    checkpoint_dir: str | None = None
    hand: str = "openhand"
    mano_path: str | None = None
    device: str = "cpu"
    generator: str = "diffusion"
    config: PipelineConfig = PipelineConfig()
    niceness: int = CHILD_NICENESS


def _serve(spec: ProcessSpec, conn) -> None:
    """Child main: load the pipeline, then answer requests until the pipe closes."""
    try:
        os.nice(spec.niceness)
    except OSError:
        pass  # not allowed here: run at the parent's priority
    try:
        from t2g_core.pipeline.text2grasp import Text2Grasp

        pipeline = Text2Grasp.from_pretrained(spec.checkpoint_dir, hand=spec.hand, mano_path=spec.mano_path,
                                              device=spec.device, generator=spec.generator, config=spec.config)
    except InputError as exc:
        conn.send(("input_error", str(exc)))
        return
    except Exception:
        conn.send(("error", traceback.format_exc()))
        return
    conn.send(("ready", None))
    while True:
        try:
            args, kwargs = conn.recv()
        except (EOFError, OSError):
            return  # the parent closed the pipe or died
        try:
            reply = ("ok", pipeline.synthesize(*args, **kwargs))
        except InputError as exc:
            reply = ("input_error", str(exc))
        except Exception:
            reply = ("error", traceback.format_exc())
        try:
            conn.send(reply)
        except (BrokenPipeError, OSError):
            return
        del reply
        release_free_memory()


def _widen_buffers(conn) -> None:
    """Ask for ``PIPE_BUFFER_BYTES`` of send and receive buffer on a ``multiprocessing`` connection
    (a Unix socket on Linux; anything else is left as it is)."""
    try:
        sock = socket.socket(fileno=os.dup(conn.fileno()))
    except OSError:
        return  # not a socket (e.g. a plain pipe)
    with sock:
        for option in (socket.SO_SNDBUF, socket.SO_RCVBUF):
            try:
                sock.setsockopt(socket.SOL_SOCKET, option, PIPE_BUFFER_BYTES)
            except OSError:
                pass


class Text2GraspProcess:
    """``Text2Grasp.synthesize`` served by a child process; thread-safe, one call at a time.

    Starting loads the models in the child and blocks until they are ready
    (raises ``InputError`` for a bad set-up such as a missing MANO file, and
    :class:`InferenceProcessError` for anything else).
    """

    def __init__(self, spec: ProcessSpec = ProcessSpec()) -> None:
        self.spec = spec
        self._ctx = mp.get_context("spawn")
        self._lock = threading.Lock()
        self._closed = False
        self._proc: Any = None
        self._conn: Any = None
        self.load_seconds = 0.0  # of the latest start
        self._start()

    @property
    def config(self) -> PipelineConfig:
        return self.spec.config

    @property
    def pid(self) -> int | None:
        return None if self._proc is None else self._proc.pid

    def _start(self) -> None:
        start = time.perf_counter()
        parent, child = self._ctx.Pipe()
        for end in (parent, child):
            _widen_buffers(end)
        proc = self._ctx.Process(target=_serve, args=(self.spec, child), name="t2g-inference", daemon=True)
        proc.start()
        child.close()  # ours is closed so that recv() sees EOF when the child dies
        if not parent.poll(START_TIMEOUT_S):
            proc.kill()
            raise InferenceProcessError(f"the inference process did not load the models in {START_TIMEOUT_S:g} s")
        try:
            kind, payload = parent.recv()
        except EOFError:
            raise InferenceProcessError(f"the inference process exited while loading (exit code {proc.exitcode})")
        if kind != "ready":
            proc.join(timeout=5.0)
            if kind == "input_error":
                raise InputError(payload)
            raise InferenceProcessError(f"the inference process could not load the models:\n{payload}")
        self._proc, self._conn = proc, parent
        self.load_seconds = time.perf_counter() - start

    def synthesize(self, points: ArrayLike, prompt: str, num_grasps: int = 20, seed: int | None = None,
                   **kwargs: Any) -> GraspSet:
        """As ``Text2Grasp.synthesize`` (same arguments, errors and result).

        :raises InferenceProcessError: the child died during the call (it is restarted for the next one).
        """
        with self._lock:
            if self._closed:
                raise InferenceProcessError("the inference process is closed")
            if self._proc is None or not self._proc.is_alive():
                self._start()
            try:
                self._conn.send(((points, prompt, num_grasps, seed), kwargs))
                kind, payload = self._conn.recv()
            except (EOFError, BrokenPipeError, ConnectionResetError) as exc:
                code = self._reap()
                if self._closed:
                    raise InferenceProcessError("the inference process was closed during the request") from exc
                raise InferenceProcessError(
                    f"the inference process died during the request (exit code {code}); "
                    f"it restarts for the next request") from exc
        if kind == "ok":
            return payload
        if kind == "input_error":
            raise InputError(payload)
        raise InferenceProcessError(f"inference failed in the child process:\n{payload}")

    def _reap(self, timeout: float = 5.0) -> int | None:
        """Close the pipe and wait for the child to end (killing it after ``timeout`` s); its exit code."""
        proc, self._proc = self._proc, None
        if self._conn is not None:
            self._conn.close()
            self._conn = None
        if proc is None:
            return None
        proc.join(timeout=timeout)
        if proc.is_alive():
            proc.kill()
            proc.join(timeout=timeout)
        return proc.exitcode

    def close(self, timeout: float = 5.0) -> None:
        """Stop the child. Idle, closing the pipe ends it; busy, it is killed and the call in hand
        raises :class:`InferenceProcessError`."""
        self._closed = True
        if self._lock.acquire(timeout=0.0):
            try:
                self._reap(timeout)
            finally:
                self._lock.release()
        elif (proc := self._proc) is not None:
            proc.kill()  # the busy call sees EOF and reaps it

    def __enter__(self) -> "Text2GraspProcess":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
