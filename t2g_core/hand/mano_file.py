"""Reading MANO-format model files safely, without chumpy.

The official ``MANO_RIGHT.pkl`` is a Python 2 pickle holding numpy arrays,
scipy sparse matrices and chumpy objects. :class:`ModelUnpickler` rebuilds
only those: numpy arrays, dtypes and scalars, plain containers and latin-1
bytes (how Python 3 writes bytes at protocol 2); sparse matrices and chumpy
objects become inert stand-ins that keep their pickled state, from which the
arrays are then taken. Any other global the file names (``os.system``,
``builtins.eval``, ...) is refused before anything is called, so loading a
file never executes code from it.
"""
from __future__ import annotations

import io
import pickle
from pathlib import Path
from typing import Any

import numpy as np
import scipy.sparse as sp

from t2g_core.domain.safe_pickle import RestrictedUnpickler
from t2g_core.errors import InputError


class Inert:
    """Stand-in for a chumpy or scipy object: keeps its pickled state, does nothing."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.args = args

    def __setstate__(self, state: Any) -> None:
        self.state = state


class ChumpyStandIn(Inert):
    """Stand-in for chumpy classes (``Ch``, its operators and reorderings)."""


class SparseStandIn(Inert):
    """Stand-in for a scipy sparse matrix as some scipy version pickled it."""

    matrix: type = sp.csc_matrix


class _CscStandIn(SparseStandIn):
    matrix = sp.csc_matrix


class _CsrStandIn(SparseStandIn):
    matrix = sp.csr_matrix


def _reconstructor(cls: type, base: type, state: Any) -> Any:
    # copyreg's protocol 0/1 object rebuild, limited to the allowed classes.
    if not (isinstance(cls, type) and issubclass(cls, Inert)) or base is not object:
        raise pickle.UnpicklingError("model file rebuilds a class that is not allowed")
    return object.__new__(cls)


_SPARSE = {"csc_matrix": _CscStandIn, "csr_matrix": _CsrStandIn}
_BUILTINS = {"object": object, "list": list, "tuple": tuple, "dict": dict}
_CHUMPY_MODULES = ("chumpy.ch", "chumpy.ch_ops", "chumpy.reordering", "chumpy.linalg",
                   "chumpy.utils")


class ModelUnpickler(RestrictedUnpickler):
    """The restricted unpickler (numpy arrays and plain containers) plus the names a MANO file
    adds: scipy sparse matrices and chumpy objects as stand-ins, and copyreg's object rebuild
    limited to them (see module doc)."""

    def find_class(self, module: str, name: str) -> Any:
        module = {"__builtin__": "builtins", "copy_reg": "copyreg"}.get(module, module)
        if module == "builtins" and name in _BUILTINS:
            return _BUILTINS[name]
        if module == "copyreg" and name == "_reconstructor":
            return _reconstructor
        if module.startswith("scipy.sparse") and name in _SPARSE:
            return _SPARSE[name]
        if module.startswith(_CHUMPY_MODULES) and name[:1].isupper():
            return ChumpyStandIn
        return super().find_class(module, name)


def _to_plain(obj: Any) -> Any:
    """Replace stand-ins by numpy arrays / scipy sparse matrices, recursively."""
    if isinstance(obj, ChumpyStandIn):
        state = getattr(obj, "state", None)
        if isinstance(state, dict):
            for key in ("x", "a"):
                if key in state:
                    return np.asarray(_to_plain(state[key]))
        raise InputError("model file holds a chumpy object without an array ('x' or 'a')")
    if isinstance(obj, SparseStandIn):
        state = getattr(obj, "state", None)
        if not isinstance(state, dict) or not {"data", "indices", "indptr"} <= set(state):
            raise InputError("model file holds a sparse matrix in an unknown layout")
        shape = state.get("_shape", state.get("shape"))
        return obj.matrix((state["data"], state["indices"], state["indptr"]), shape=shape)
    if isinstance(obj, dict):
        return {k: _to_plain(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_to_plain(v) for v in obj]
    return obj


def loads_model(data: bytes) -> dict[str, Any]:
    """Model dict from the bytes of a MANO-format pickle (see :func:`load_model_file`)."""
    try:
        obj = ModelUnpickler(io.BytesIO(data), encoding="latin1").load()
    except pickle.UnpicklingError as exc:
        raise InputError(f"not a usable MANO-format model file: {exc}") from None
    except (EOFError, ValueError, TypeError, AttributeError, IndexError, KeyError) as exc:
        raise InputError(f"not a readable MANO-format model file ({type(exc).__name__}: {exc})") \
            from None
    if not isinstance(obj, dict):
        raise InputError("a MANO-format model file holds a dict; this one does not")
    return _to_plain(obj)


def load_model_file(path: str | Path) -> dict[str, Any]:
    """Load a MANO-format model file (official MANO_RIGHT.pkl or the open hand) as plain arrays.

    Returns the file's dict with chumpy objects replaced by numpy arrays and
    sparse matrices as scipy.sparse matrices. Raises InputError when the file
    is missing, unreadable, or names anything but the allowed classes.
    """
    p = Path(path)
    if not p.is_file():
        raise InputError(f"hand model file not found: {p}")
    return loads_model(p.read_bytes())

