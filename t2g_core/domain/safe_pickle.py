"""Read pickled data without running code from the file.

A pickle can name any importable callable and have it called while loading;
``RestrictedUnpickler`` resolves only the names needed to rebuild numpy
arrays, dtypes and scalars, a few builtin containers, ``OrderedDict`` and
latin-1 bytes (how protocol-2 pickles store bytes), so a file can yield
nested dicts, lists, tuples, sets, strings, numbers and numpy arrays, and
nothing else. Anything else in the stream is refused before it runs.
Readers of richer formats (the MANO model file, ``t2g_core.hand.mano_file``)
subclass it and resolve their own few names first.
"""
from __future__ import annotations

import collections
import functools
import importlib
import io
import pickle
from pathlib import Path
from typing import Any

from t2g_core.errors import InputError


def _numpy_core(module: str):
    """numpy 2 moved ``numpy.core`` to ``numpy._core``; old and new pickles name either."""
    try:
        return importlib.import_module(f"numpy._core.{module}")
    except ImportError:  # numpy < 2
        return importlib.import_module(f"numpy.core.{module}")


def _latin1_encode(text: str, encoding: str = "latin1") -> bytes:
    # How Python 3 pickles bytes at protocol 2; no other codec is needed, so none is allowed.
    if encoding.replace("-", "").lower() not in ("latin1", "iso88591"):
        raise RefusedGlobal(f"the pickle encodes bytes with codec {encoding!r}, which is not allowed")
    return text.encode("latin1")


def _frombuffer(buf: Any, dtype: Any, shape: Any, order: str) -> Any:
    # numpy's protocol-5 array rebuild, as a writable copy.
    import numpy as np

    return np.frombuffer(buf, dtype=dtype).reshape(shape, order=order).copy()


@functools.lru_cache(maxsize=1)
def _allowed() -> dict[tuple[str, str], Any]:
    """(module, name) -> object, for every global a pickle of arrays and containers may name."""
    import numpy as np

    multiarray = _numpy_core("multiarray")
    found = {
        ("numpy", "ndarray"): np.ndarray,
        ("numpy", "dtype"): np.dtype,
        ("collections", "OrderedDict"): collections.OrderedDict,
        ("_codecs", "encode"): _latin1_encode,
        ("codecs", "encode"): _latin1_encode,
    }
    for builtins in ("builtins", "__builtin__"):  # protocols < 3 rebuild these by calling them
        for kind in (set, frozenset, bytearray, complex):
            found[(builtins, kind.__name__)] = kind
    for core in ("numpy.core", "numpy._core"):
        found[(f"{core}.multiarray", "_reconstruct")] = multiarray._reconstruct
        found[(f"{core}.multiarray", "scalar")] = multiarray.scalar
        found[(f"{core}.numeric", "_frombuffer")] = _frombuffer
    for name in ("bool_", "int8", "int16", "int32", "int64", "uint8", "uint16", "uint32", "uint64",
                 "float16", "float32", "float64", "complex64", "complex128"):
        found[("numpy", name)] = getattr(np, name)  # dtype classes, as numpy >= 1.25 pickles dtypes
    for name in ("Int8DType", "Int16DType", "Int32DType", "Int64DType", "UInt8DType", "UInt16DType",
                 "UInt32DType", "UInt64DType", "Float16DType", "Float32DType", "Float64DType", "BoolDType",
                 "Complex64DType", "Complex128DType", "StrDType", "BytesDType", "ObjectDType"):
        if hasattr(np, "dtypes") and hasattr(np.dtypes, name):
            found[("numpy.dtypes", name)] = getattr(np.dtypes, name)
    return found


class RefusedGlobal(pickle.UnpicklingError):
    """The stream names a class or callable outside the allowed set."""


class RestrictedUnpickler(pickle.Unpickler):
    """A ``pickle.Unpickler`` that only resolves the names of the module doc."""

    def find_class(self, module: str, name: str) -> Any:
        allowed = _allowed()
        if (module, name) not in allowed:
            raise RefusedGlobal(f"refusing to load {module}.{name}, which is not allowed (only numpy "
                                "arrays and plain containers are)")
        return allowed[(module, name)]


def load_pickle(source: str | Path | bytes, *, encoding: str = "latin1") -> Any:
    """The object stored in a pickle file (or bytes), if it holds only numpy arrays and plain containers.

    encoding: how Python 2 ``str`` objects are decoded ('latin1' also keeps
    numpy arrays from Python 2 pickles intact). Raises InputError for a
    missing file, a corrupt stream, or any other class or callable.
    """
    if isinstance(source, (bytes, bytearray)):
        data, where = bytes(source), "pickle data"
    else:
        path = Path(source)
        if not path.is_file():
            raise InputError(f"pickle file not found: {path}")
        data, where = path.read_bytes(), str(path)
    try:
        return RestrictedUnpickler(io.BytesIO(data), encoding=encoding).load()
    except RefusedGlobal as exc:
        raise InputError(f"{where}: {exc}; convert it to .json or .npz if it holds other types") from exc
    except (pickle.UnpicklingError, EOFError, ValueError, TypeError, AttributeError, IndexError, KeyError,
            MemoryError) as exc:
        raise InputError(f"{where}: not a readable pickle ({type(exc).__name__}: {exc})") from exc
