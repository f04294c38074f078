"""Hand freed heap memory back to the operating system (glibc), for long-running servers.

glibc keeps freed blocks in per-thread arenas, so a server that builds and
drops large arrays for every request grows its resident memory for a while
after start without leaking. ``malloc_trim`` returns those free pages; it
is cheap, and a no-op where glibc is absent.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import functools


@functools.lru_cache(maxsize=1)
def _libc():
    name = ctypes.util.find_library("c")
    try:
        lib = ctypes.CDLL(name) if name else None
    except OSError:
        return None
    return lib if lib is not None and hasattr(lib, "malloc_trim") else None


def release_free_memory() -> bool:
    """Return free heap pages to the OS; True if glibc's ``malloc_trim`` ran."""
    lib = _libc()
    if lib is None:
        return False
    lib.malloc_trim(ctypes.c_size_t(0))
    return True
