"""The restricted unpickler: arrays and containers load, code never runs."""
import collections
import os
import pickle

import numpy as np
import pytest

from t2g_core import InputError
from t2g_core.data.readers import load_pickle

DATA = {
    "pose": np.arange(48, dtype=np.float32),
    "faces": np.arange(12, dtype=np.int64).reshape(4, 3),
    "fortran": np.asfortranarray(np.ones((3, 4))),
    "names": np.array(["a", "bc"]),
    "scalar": np.float64(2.5),
    "count": np.int32(3),
    "nested": [1, (2.0, "x"), {"k": None}],
    "set": {1, 2},
    "ordered": collections.OrderedDict(a=1),
    "bytes": b"\x00\x01",
    "flag": True,
}


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_round_trip_of_arrays_and_containers(protocol):
    out = load_pickle(pickle.dumps(DATA, protocol=protocol))
    assert set(out) == set(DATA)
    for key, value in DATA.items():
        if isinstance(value, np.ndarray):
            assert out[key].dtype == value.dtype
            np.testing.assert_array_equal(out[key], value)
        else:
            assert out[key] == value


class CallsSystem:
    def __reduce__(self):
        return (os.system, ("echo unsafe",))


class Plain:
    pass


@pytest.mark.parametrize("payload", [CallsSystem(), Plain(), [np.ones(2), Plain()]])
def test_other_classes_and_callables_are_refused(payload):
    with pytest.raises(InputError, match="refusing"):
        load_pickle(pickle.dumps(payload))


def test_missing_and_truncated_files(tmp_path):
    with pytest.raises(InputError, match="not found"):
        load_pickle(tmp_path / "none.pkl")
    path = tmp_path / "cut.pkl"
    path.write_bytes(pickle.dumps(DATA)[:40])
    with pytest.raises(InputError):
        load_pickle(path)


def test_bytes_in_another_codec_are_refused():
    # A protocol-2 bytes rebuild naming base64 instead of latin-1.
    data = b"\x80\x02c_codecs\nencode\nq\x00X\x01\x00\x00\x00aX\x06\x00\x00\x00base64\x86R."
    with pytest.raises(InputError, match="codec"):
        load_pickle(data)
    assert load_pickle(pickle.dumps({"b": b"\x00\xff"}, protocol=2)) == {"b": b"\x00\xff"}
