"""The contract of Jazzy's ``sensor_msgs_py.point_cloud2``, checked on ``msg_adapters.point_cloud2``.

sensor_msgs_py does not install here, so each expected message is built field
by field from its documented layout, and the checks follow the reference's
documented behaviour: names, signatures, message layout, padded structured
arrays, and ``AssertionError`` where the reference asserts.
"""
from __future__ import annotations

import inspect
import sys

import numpy as np
import pytest
from numpy.lib.recfunctions import structured_to_unstructured
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import Header

from msg_adapters import point_cloud2 as pc2
from t2g_core.errors import InputError

ROWS = [(0.0, 0.1, 0.2), (1.0, 1.1, 1.2), (2.0, 2.1, 2.2), (3.0, 3.1, 3.2), (4.0, np.nan, 4.2), (5.0, 5.1, 5.2)]
XYZ = np.array(ROWS, dtype=np.float32)
NATIVE_BIG = sys.byteorder != "little"


def _f(name, offset, datatype=PointField.FLOAT32, count=1):
    return PointField(name=name, offset=offset, datatype=datatype, count=count)


XYZ_FIELDS = [_f("x", 0), _f("y", 4), _f("z", 8)]
XYZ_DTYPE = np.dtype([("x", "f4"), ("y", "f4"), ("z", "f4")])
MIXED = np.array([tuple(r) for r in XYZ], dtype=[("a", np.float32), ("b", np.float64), ("c", np.uint8)])
MIXED_FIELDS = [_f("a", 0), _f("b", 4, PointField.FLOAT64), _f("c", 12, PointField.UINT8)]


def _message(fields, data: bytes, *, width, height=1, point_step, frame_id="frame") -> PointCloud2:
    """A PointCloud2 built by hand, as the reference's create_cloud lays it out."""
    return PointCloud2(
        header=Header(frame_id=frame_id),
        height=height,
        width=width,
        is_dense=False,
        is_bigendian=NATIVE_BIG,
        fields=fields,
        point_step=point_step,
        row_step=point_step * width,
        data=bytearray(data),
    )


PCD = _message(XYZ_FIELDS, XYZ.tobytes(), width=6, point_step=12)
MIXED_CLOUD = _message(MIXED_FIELDS, MIXED.tobytes(), width=6, point_step=MIXED.dtype.itemsize)


@pytest.mark.parametrize(
    "name, params",
    [
        ("read_points", [("cloud", None), ("field_names", None), ("skip_nans", False), ("uvs", None),
                         ("reshape_organized_cloud", False)]),
        ("read_points_numpy", [("cloud", None), ("field_names", None), ("skip_nans", False), ("uvs", None),
                               ("reshape_organized_cloud", False)]),
        ("read_points_list", [("cloud", None), ("field_names", None), ("skip_nans", False), ("uvs", None)]),
        ("create_cloud", [("header", None), ("fields", None), ("points", None), ("point_step", None)]),
        ("create_cloud_xyz32", [("header", None), ("points", None)]),
        ("dtype_from_fields", [("fields", None), ("point_step", None)]),
    ],
)
def test_public_functions_have_the_reference_signatures(name, params):
    signature = inspect.signature(getattr(pc2, name))
    got = [(p.name, None if p.default is inspect.Parameter.empty else p.default)
           for p in signature.parameters.values()]
    assert got == params
    assert all(p.kind is inspect.Parameter.POSITIONAL_OR_KEYWORD for p in signature.parameters.values())


def test_module_constants():
    assert pc2.DUMMY_FIELD_PREFIX == "unnamed_field"
    assert pc2._DATATYPES == {
        PointField.INT8: np.dtype(np.int8), PointField.UINT8: np.dtype(np.uint8),
        PointField.INT16: np.dtype(np.int16), PointField.UINT16: np.dtype(np.uint16),
        PointField.INT32: np.dtype(np.int32), PointField.UINT32: np.dtype(np.uint32),
        PointField.FLOAT32: np.dtype(np.float32), PointField.FLOAT64: np.dtype(np.float64),
    }
    assert pc2.PointCloud2 is PointCloud2 and pc2.PointField is PointField and pc2.Header is Header


def test_create_cloud_from_tuples_equals_the_reference_layout():
    assert pc2.create_cloud(Header(frame_id="frame"), XYZ_FIELDS, ROWS) == PCD
    assert pc2.create_cloud(Header(frame_id="other"), XYZ_FIELDS, ROWS) != PCD
    assert pc2.create_cloud_xyz32(Header(frame_id="frame"), ROWS) == PCD
    assert pc2.create_cloud_xyz32(Header(frame_id="frame"), XYZ) == PCD


def test_create_cloud_organised_and_count_fields():
    grid = XYZ.reshape(2, 3, 3)  # (width, height, fields)
    organised = _message(XYZ_FIELDS, grid.tobytes(), width=2, height=3, point_step=12)
    assert pc2.create_cloud_xyz32(Header(frame_id="frame"), grid) == organised
    np.testing.assert_array_equal(
        structured_to_unstructured(pc2.read_points(organised, reshape_organized_cloud=True)), grid
    )
    vector = [_f("x", 0, count=3)]
    assert pc2.create_cloud(Header(frame_id="frame"), vector, XYZ) == _message(
        vector, XYZ.tobytes(), width=6, point_step=12
    )
    assert pc2.read_points(_message(vector, XYZ.tobytes(), width=6, point_step=12)).dtype.names == (
        "x_0", "x_1", "x_2"
    )


def test_create_cloud_mixed_datatypes_and_read_back():
    cloud = pc2.create_cloud(Header(frame_id="frame"), MIXED_FIELDS, MIXED)
    assert cloud == MIXED_CLOUD
    points = pc2.read_points(cloud)
    assert points.dtype == MIXED.dtype
    for name in MIXED.dtype.names:
        np.testing.assert_array_equal(points[name], MIXED[name])


def test_create_cloud_keeps_the_padding_of_a_structured_array():
    padded = np.array(ROWS, dtype=np.dtype({"names": ["x", "y", "z"], "formats": ["f4"] * 3,
                                            "offsets": [0, 4, 8], "itemsize": 20}))
    for point_step in (None, 20):
        cloud = pc2.create_cloud(Header(frame_id="frame"), XYZ_FIELDS, padded, point_step)
        assert cloud.point_step == 20 and cloud.row_step == 120 and len(cloud.data) == 120
        np.testing.assert_array_equal(pc2.read_points_numpy(cloud), XYZ)
    with pytest.raises(AssertionError, match="does not match"):
        pc2.create_cloud(Header(), XYZ_FIELDS, padded, pc2.dtype_from_fields(XYZ_FIELDS).itemsize)
    # An unstructured array gets the padding from point_step.
    cloud = pc2.create_cloud(Header(), XYZ_FIELDS, XYZ, point_step=20)
    assert cloud.point_step == 20 and len(cloud.data) == 120
    np.testing.assert_array_equal(pc2.read_points_numpy(cloud), XYZ)


def test_read_points_with_a_large_point_step():
    padded = np.zeros(6, dtype=np.dtype({"names": ["x", "y", "z"], "formats": ["f4"] * 3,
                                         "offsets": [0, 4, 8], "itemsize": 123}))
    for k, name in enumerate("xyz"):
        padded[name] = XYZ[:, k]
    cloud = _message(XYZ_FIELDS, padded.tobytes(), width=6, point_step=123)
    np.testing.assert_array_equal(pc2.read_points_numpy(cloud), XYZ)


def test_read_points_fields_nans_and_lists():
    np.testing.assert_array_equal(structured_to_unstructured(pc2.read_points(PCD)), XYZ)
    np.testing.assert_array_equal(pc2.read_points_numpy(PCD, field_names=["x", "z"]), XYZ[:, [0, 2]])
    np.testing.assert_array_equal(pc2.read_points_numpy(PCD, skip_nans=True), XYZ[[0, 1, 2, 3, 5]])
    rows = pc2.read_points_list(PCD)
    assert [r._fields for r in rows] == [("x", "y", "z")] * 6
    np.testing.assert_array_equal(np.array(rows, dtype=np.float32), XYZ)
    same = np.array([tuple(r) for r in XYZ], dtype=[("a", "f4"), ("b", "f4"), ("c", "u1")])
    fields = [_f("a", 0), _f("b", 4), _f("c", 8, PointField.UINT8)]
    cloud = _message(fields, same.tobytes(), width=6, point_step=same.dtype.itemsize)
    assert pc2.read_points_numpy(cloud, field_names=("a", "b")).shape == (6, 2)


def _raises(kinds, call, match):
    with pytest.raises(kinds) as info:
        call()
    assert isinstance(info.value, InputError), type(info.value).__mro__
    assert match in str(info.value), str(info.value)
    return info.value


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: pc2.read_points("not a cloud"), "expected a sensor_msgs/msg/PointCloud2"),
        (lambda: pc2.read_points_list(object()), "expected a sensor_msgs/msg/PointCloud2"),
        (lambda: pc2.read_points(PCD, field_names=["x", "intensity"]), "no field ['intensity']"),
        (lambda: pc2.read_points_numpy(MIXED_CLOUD), "different datatypes"),
        (lambda: pc2.dtype_from_fields([_f("x", 0, count=0)]), "count 0"),
        (lambda: pc2.dtype_from_fields([_f("x", 0), _f("x", 4)]), "'x' twice"),
        (lambda: pc2.create_cloud(Header(), MIXED_FIELDS, np.zeros((2, 3), np.float32)), "same datatype"),
        (lambda: pc2.create_cloud(Header(), XYZ_FIELDS, MIXED), "does not match"),
        (lambda: pc2.create_cloud(Header(), XYZ_FIELDS, np.zeros((2, 2, 2), XYZ_DTYPE)),
         "at most 2"),
        (lambda: pc2.create_cloud_xyz32(Header(), np.zeros((2, 2, 2, 3), np.float32)), "at most 2"),
    ],
)
def test_where_the_reference_asserts_an_assertion_error_with_a_message(call, match):
    error = _raises(AssertionError, call, match)
    assert isinstance(error, pc2.CloudAssertionError) and isinstance(error, ValueError)


def test_uvs_out_of_range_and_unknown_datatype_keep_the_reference_error_types():
    _raises(IndexError, lambda: pc2.read_points(PCD, uvs=[6]), "out of range")
    error = _raises(KeyError, lambda: pc2.dtype_from_fields([_f("x", 0, datatype=9)]), "datatype 9")
    assert str(error).startswith("PointField 'x'")  # a message, not a quoted repr


def test_code_written_for_sensor_msgs_py_catches_assertion_error():
    def legacy_reader(cloud):
        try:
            return pc2.read_points_numpy(cloud)
        except AssertionError:
            return pc2.read_points(cloud)

    assert legacy_reader(MIXED_CLOUD).dtype == MIXED.dtype
    assert legacy_reader(PCD).shape == (6, 3)


def test_documented_extensions_beyond_the_reference():
    """Inputs the reference fails on (see the module docstring) give what they mean here."""
    strided = np.array(ROWS, dtype=XYZ_DTYPE).repeat(2)[::2]  # a view that is not contiguous
    fields = (f for f in XYZ_FIELDS)  # the reference indexes fields[0]
    assert pc2.create_cloud(Header(frame_id="frame"), fields, strided) == PCD
    odd = [_f("x-y", 0), _f("", 4), _f("z", 8, count=2)]
    rows = pc2.read_points_list(pc2.create_cloud(Header(), odd, XYZ[:, [0, 1, 2, 2]][:2]))
    assert rows[0]._fields == ("_0", "unnamed_field_1", "z_0", "z_1")  # identifiers namedtuple accepts
    assert tuple(rows[1]) == (1.0, float(np.float32(1.1)), float(np.float32(1.2)), float(np.float32(1.2)))
