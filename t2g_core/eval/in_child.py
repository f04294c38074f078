"""Run one computation in a forked child process, for code whose memory only a process's end frees.

PyBullet never frees a collision shape made from a vertex list (about 0.6 MB
per simulated hand, through ``resetSimulation`` and ``disconnect`` alike), so
an evaluation that simulates thousands of grasps in its own process grows by
gigabytes. A forked child inherits the arguments as they are (nothing is
pickled on the way in, caches included), computes the same numbers the parent
would, and hands back only a float array; its memory ends with it.

Limits of a forked child: warnings it raises go to stderr, not to the
parent's ``warnings`` filters; it cannot start processes of its own (it is a
daemon); an exception in it reaches the parent as RuntimeError with its
traceback. A lock another thread of the parent held at the fork stays held in
the child, so a child that does not answer within ``CHILD_TIMEOUT_S`` is
killed and the computation is made in the parent instead (with a warning).
"""
from __future__ import annotations

import json
import multiprocessing
import traceback
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

CHILD_TIMEOUT_S = 1800.0  # far above any one request's simulation (seconds), so only a stuck child meets it


def call_in_child(fn: Callable[..., Any], *args: Any, **kwargs: Any) -> np.ndarray:
    """``fn(*args, **kwargs)`` as a float64 array (of the shape numpy reads it as), computed in a
    forked child process; in this one where the platform cannot fork, where this process is itself
    a daemon (which may not have children), or when the child is stuck.
    Raises RuntimeError with the child's traceback when ``fn`` fails there, or when the child dies
    without an answer (killed, out of memory)."""
    def here() -> np.ndarray:
        return np.array(fn(*args, **kwargs), dtype=np.float64)

    if "fork" not in multiprocessing.get_all_start_methods() or multiprocessing.current_process().daemon:
        return here()
    name = getattr(fn, "__name__", repr(fn))
    ctx = multiprocessing.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    child = ctx.Process(target=_answer, args=(send, fn, args, kwargs), daemon=True)
    child.start()
    send.close()
    try:
        if not recv.poll(CHILD_TIMEOUT_S):
            child.kill()
            warnings.warn(f"the child process computing {name} gave no answer in {CHILD_TIMEOUT_S:.0f} s; "
                          "computed here instead", RuntimeWarning, stacklevel=2)
            return here()
        header = json.loads(recv.recv_bytes())
        if "error" in header:
            raise RuntimeError(f"{name} failed in its child process:\n{header['error']}")
        return np.frombuffer(recv.recv_bytes(), dtype=np.float64).reshape(header["shape"]).copy()
    except (EOFError, OSError):  # the pipe closed before (or while) the answer came
        raise RuntimeError(f"the child process computing {name} ended without an answer "
                           "(killed, or out of memory?)") from None
    finally:
        recv.close()
        child.join()


def _answer(send, fn: Callable[..., Any], args: tuple, kwargs: dict) -> None:
    """The child's side: the result's shape as JSON, then its float64 bytes; or the traceback."""
    try:
        out = np.array(fn(*args, **kwargs), dtype=np.float64, order="C")
    except BaseException:  # everything goes back to the parent, which raises it
        send.send_bytes(json.dumps({"error": traceback.format_exc()}).encode())
    else:
        send.send_bytes(json.dumps({"shape": list(out.shape)}).encode())
        send.send_bytes(out.tobytes())
    finally:
        send.close()
