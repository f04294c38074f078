"""Run one computation in a forked child process, for code whose memory only a process's end frees.

PyBullet never frees a collision shape made from a vertex list (about 0.6 MB
per simulated hand, through ``resetSimulation`` and ``disconnect`` alike), so
an evaluation that simulates thousands of grasps in its own process grows by
gigabytes. A forked child inherits the arguments as they are (nothing is
pickled on the way in, caches included), computes the same numbers the parent
would, and hands back only a float array; its memory ends with it.
"""
from __future__ import annotations

import json
import multiprocessing
import traceback
from collections.abc import Callable
from typing import Any

import numpy as np


def call_in_child(fn: Callable[..., Any], *args: Any, **kwargs: Any) -> np.ndarray:
    """``fn(*args, **kwargs)`` as a float64 array, computed in a forked child process.

    Where the platform cannot fork, it is computed here instead. Raises RuntimeError with the
    child's traceback when ``fn`` fails there or the child dies without an answer.
    """
    if "fork" not in multiprocessing.get_all_start_methods():
        return np.asarray(fn(*args, **kwargs), dtype=np.float64)
    ctx = multiprocessing.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    child = ctx.Process(target=_answer, args=(send, fn, args, kwargs), daemon=True)
    child.start()
    send.close()
    try:
        header = json.loads(recv.recv_bytes())
        if "error" in header:
            raise RuntimeError(f"{getattr(fn, '__name__', fn)} failed in its child process:\n{header['error']}")
        return np.frombuffer(recv.recv_bytes(), dtype=np.float64).reshape(header["shape"]).copy()
    except EOFError:
        raise RuntimeError(f"the child process computing {getattr(fn, '__name__', fn)} ended without an answer "
                           "(killed, or out of memory?)") from None
    finally:
        recv.close()
        child.join()


def _answer(send, fn: Callable[..., Any], args: tuple, kwargs: dict) -> None:
    """The child's side: the result's shape as JSON, then its float64 bytes; or the traceback."""
    try:
        out = np.ascontiguousarray(fn(*args, **kwargs), dtype=np.float64)
    except BaseException:  # everything goes back to the parent, which raises it
        send.send_bytes(json.dumps({"error": traceback.format_exc()}).encode())
    else:
        send.send_bytes(json.dumps({"shape": list(out.shape)}).encode())
        send.send_bytes(out.tobytes())
    finally:
        send.close()
