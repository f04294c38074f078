"""Byte-reproducible ``.npz`` files, so a dataset's hash depends only on its arrays.

``numpy.savez`` stamps each zip entry with the current time, so two builds of
the same data would hash differently; here every entry gets a fixed date and
the entries are written in sorted order. The files load with ``numpy.load``.
"""
from __future__ import annotations

import hashlib
import zipfile
from pathlib import Path
from typing import Iterable, Mapping

import numpy as np

from t2g_core.domain.atomic_file import atomic_path

_FIXED_DATE = (1980, 1, 1, 0, 0, 0)  # the earliest date a zip entry can hold


def save_npz(path: str | Path, arrays: Mapping[str, np.ndarray], *, compress: bool = True) -> None:
    """Write ``arrays`` to ``path`` atomically (temporary file, then rename); no pickles allowed."""
    method = zipfile.ZIP_DEFLATED if compress else zipfile.ZIP_STORED
    with atomic_path(path) as tmp, zipfile.ZipFile(tmp, "w", compression=method) as zf:
        for key in sorted(arrays):
            info = zipfile.ZipInfo(f"{key}.npy", date_time=_FIXED_DATE)
            info.compress_type = method
            with zf.open(info, "w", force_zip64=True) as fid:
                np.lib.format.write_array(fid, np.asanyarray(arrays[key]), allow_pickle=False)


def load_npz(path: str | Path) -> dict[str, np.ndarray]:
    """All arrays of an ``.npz`` file (pickles refused)."""
    with np.load(path, allow_pickle=False) as data:
        return {k: data[k] for k in data.files}


def sha256_files(paths: Iterable[str | Path]) -> str:
    """sha256 over the bytes of ``paths`` in the given order."""
    digest = hashlib.sha256()
    for p in paths:
        with open(p, "rb") as fh:
            for chunk in iter(lambda: fh.read(1 << 20), b""):
                digest.update(chunk)
    return digest.hexdigest()
