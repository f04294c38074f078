"""sensor_msgs/PointCloud2 <-> numpy, with the API of ``sensor_msgs_py.point_cloud2``.

The ROS wheels that install here do not ship ``sensor_msgs_py``, so this module
offers its functions with the same names, arguments, defaults and results
(``read_points``, ``read_points_numpy``, ``read_points_list``, ``create_cloud``,
``create_cloud_xyz32``, ``dtype_from_fields``, ``DUMMY_FIELD_PREFIX``,
``_DATATYPES``), as in ROS 2 Jazzy. ``create_cloud(header, fields, points,
point_step=None)`` takes the point step of a padded structured array from its
itemsize, as sensor_msgs_py does since ros2/common_interfaces#295 (releases
without that change assert there).

Where the reference asserts, the error raised here is a
:class:`CloudAssertionError`: both an ``AssertionError`` (so code written for
sensor_msgs_py keeps working) and a :class:`t2g_core.InputError` (a
``ValueError``) with a message that says what to change. ``uvs`` out of range
raise :class:`CloudIndexError` (also an ``IndexError``) and an unknown
PointField datatype :class:`CloudKeyError` (also a ``KeyError``), as numpy and
the reference's lookup do. Other bad input raises ``InputError``.

Deliberate differences, each where the reference fails or misreads:

- ``row_step`` padding between rows is honoured (the reference ignores it).
- A cloud in the foreign byte order is returned as a byte-swapped copy; the
  message is never modified (the reference swaps ``cloud.data`` in place, so a
  second read returns garbage).
- Sizes are checked: ``data`` shorter or longer than height, width, point_step
  and row_step say raises ``InputError`` (the reference raises ``TypeError``
  when too short and ignores extra bytes).
- Any object with the PointCloud2 attributes is accepted (e.g. a message
  deserialised by rosbags), not only ``sensor_msgs.msg.PointCloud2``.
- ``read_points_list`` defaults to all (sub)field names, so count > 1 and
  unnamed fields work (the reference asserts), renames field names that are
  not Python identifiers, and gives Python numbers rather than numpy scalars.
- ``read_points_numpy`` checks the datatypes of the fields it reads (the
  reference checks the named PointFields before expanding count > 1).
- ``create_cloud`` also takes non-contiguous arrays and generators of fields.

Like the reference, an organised cloud reshaped by ``read_points`` has shape
``(width, height)`` and ``create_cloud`` reads a 2-D array as
``(width, height)`` (see ros2/common_interfaces#236); the two round-trip.

:func:`xyz_from_cloud` is the fast path the product uses: (N, 3) float64
coordinates, in the cloud's frame and units (metres for ROS), from strided
views of the message buffer.
"""
from __future__ import annotations

import array
import sys
from collections import namedtuple
from typing import Any, Iterable, NamedTuple

import numpy as np
from numpy.lib.recfunctions import structured_to_unstructured, unstructured_to_structured
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import Header

from t2g_core.errors import InputError

__all__ = [
    "CloudAssertionError",
    "CloudIndexError",
    "CloudKeyError",
    "DATATYPES",
    "DUMMY_FIELD_PREFIX",
    "create_cloud",
    "create_cloud_xyz32",
    "dtype_from_fields",
    "read_points",
    "read_points_list",
    "read_points_numpy",
    "xyz_from_cloud",
]

#: PointField datatype constant -> numpy dtype (native byte order).
DATATYPES: dict[int, np.dtype] = {
    PointField.INT8: np.dtype(np.int8),
    PointField.UINT8: np.dtype(np.uint8),
    PointField.INT16: np.dtype(np.int16),
    PointField.UINT16: np.dtype(np.uint16),
    PointField.INT32: np.dtype(np.int32),
    PointField.UINT32: np.dtype(np.uint32),
    PointField.FLOAT32: np.dtype(np.float32),
    PointField.FLOAT64: np.dtype(np.float64),
}
#: The name ``sensor_msgs_py.point_cloud2`` uses for the same map.
_DATATYPES = DATATYPES

#: Prefix of the name given to a field whose name is empty: ``unnamed_field_<index>``.
DUMMY_FIELD_PREFIX = "unnamed_field"



class CloudAssertionError(InputError, AssertionError):
    """Bad cloud, fields or points where ``sensor_msgs_py.point_cloud2`` raises ``AssertionError``."""


class CloudIndexError(InputError, IndexError):
    """``uvs`` index out of range (the reference raises numpy's ``IndexError``)."""


class CloudKeyError(InputError, KeyError):
    """Unknown PointField datatype (the reference raises ``KeyError``)."""

    __str__ = InputError.__str__  # KeyError would print the message as a quoted repr


_CLOUD_ATTRS = ("fields", "height", "width", "point_step", "row_step", "data", "is_bigendian", "is_dense")


def dtype_from_fields(fields: Iterable[PointField], point_step: int | None = None) -> np.dtype:
    """Structured numpy dtype (native byte order) for the PointFields of a cloud.

    A field with ``count > 1`` becomes ``name_0 .. name_{count-1}``; an empty
    name becomes ``unnamed_field_<index>``. ``point_step`` (bytes) sets the
    itemsize; by default it is the end of the last field.

    :raises CloudKeyError: an unknown datatype.
    :raises CloudAssertionError: a count below 1 or a (sub)field name twice.
    """
    names: list[str] = []
    formats: list[str] = []
    offsets: list[int] = []
    for i, field in enumerate(fields):
        datatype = DATATYPES.get(int(field.datatype))
        if datatype is None:
            raise CloudKeyError(
                f"PointField {field.name!r} has datatype {field.datatype}; "
                f"expected one of INT8=1 .. FLOAT64=8"
            )
        if int(field.count) < 1:
            raise CloudAssertionError(
                f"PointField {field.name!r} has count {field.count}; it must be at least 1"
            )
        name = field.name or f"{DUMMY_FIELD_PREFIX}_{i}"
        for k in range(int(field.count)):
            sub = f"{name}_{k}" if field.count > 1 else name
            if sub in names:
                raise CloudAssertionError(
                    f"PointCloud2 has the field name {sub!r} twice; field names must be unique"
                )
            names.append(sub)
            formats.append(datatype.str)
            offsets.append(int(field.offset) + k * datatype.itemsize)
    spec: dict[str, Any] = {"names": names, "formats": formats, "offsets": offsets}
    if point_step is not None:
        end = max((o + np.dtype(f).itemsize for o, f in zip(offsets, formats)), default=0)
        if point_step < end:
            raise InputError(f"point_step {point_step} is smaller than the fields need ({end} bytes)")
        spec["itemsize"] = int(point_step)
    return np.dtype(spec)


def _layout(cloud: Any) -> tuple[np.dtype, np.ndarray, int, int, int]:
    """Check a cloud's sizes; return (dtype in the message's byte order, bytes, height, width, row_step).

    ``row_step`` is the stride between rows in bytes (only used when height > 1).
    """
    missing = [a for a in _CLOUD_ATTRS if not hasattr(cloud, a)]
    if missing:
        raise CloudAssertionError(
            f"expected a sensor_msgs/msg/PointCloud2, got {type(cloud).__name__} without {', '.join(missing)}"
        )
    height, width = int(cloud.height), int(cloud.width)
    point_step, row_step = int(cloud.point_step), int(cloud.row_step)
    dtype = dtype_from_fields(cloud.fields, point_step=point_step)
    dtype = dtype.newbyteorder(">" if cloud.is_bigendian else "<")
    buf = np.frombuffer(cloud.data, dtype=np.uint8)
    n = height * width
    if n == 0:
        return dtype, buf, height, width, row_step
    if point_step <= 0:
        raise InputError(f"PointCloud2 has {n} points but point_step {point_step}; it must be positive")
    row_bytes = width * point_step
    if height > 1 and row_step < row_bytes:
        raise InputError(
            f"PointCloud2 row_step {row_step} is smaller than width*point_step = {width}*{point_step}"
        )
    stride = row_step if height > 1 else row_bytes
    least, most = (height - 1) * stride + row_bytes, max(height * row_step, (height - 1) * stride + row_bytes)
    if not least <= buf.size <= most:
        raise InputError(
            f"PointCloud2 data has {buf.size} bytes but height={height}, width={width}, "
            f"point_step={point_step}, row_step={row_step} need {least}"
            + (f"..{most}" if most > least else "")
        )
    return dtype, buf, height, width, stride


def _points_view(cloud: Any) -> np.ndarray:
    """All points, flat, as a structured array in the message's byte order.

    A view of ``cloud.data`` when rows are not padded, else a compact copy.
    """
    dtype, buf, height, width, stride = _layout(cloud)
    n = height * width
    if n == 0:
        return np.zeros(0, dtype=dtype)
    grid = np.ndarray((height, width), dtype=dtype, buffer=buf, strides=(stride, dtype.itemsize))
    return grid.reshape(n)


def read_points(
    cloud: PointCloud2,
    field_names: list[str] | None = None,
    skip_nans: bool = False,
    uvs: Iterable | None = None,
    reshape_organized_cloud: bool = False,
) -> np.ndarray:
    """Points of a PointCloud2 as a structured numpy array (native byte order).

    :param field_names: fields to read (default all), in this order.
    :param skip_nans: drop points with a NaN in any read field (only when
        ``cloud.is_dense`` is False, as the reference does).
    :param uvs: flat indices (``v * width + u``) of the points to return,
        applied after ``skip_nans``.
    :param reshape_organized_cloud: return shape ``(width, height)`` when
        ``height > 1`` (the reference's convention).
    :return: a view of ``cloud.data`` when the byte order is native and rows are
        not padded, else a copy; values in the cloud's units.
    :raises CloudAssertionError: not a cloud, or an unknown field name.
    :raises CloudIndexError: ``uvs`` out of range.
    """
    points = _points_view(cloud)
    if field_names is not None:
        field_names = list(field_names)
        unknown = [f for f in field_names if f not in points.dtype.names]
        if unknown:
            raise CloudAssertionError(
                f"PointCloud2 has no field {unknown}; its fields are {list(points.dtype.names)}"
            )
        points = points[field_names]
    if not points.dtype.isnative:
        points = points.astype(points.dtype.newbyteorder("="))
    if skip_nans and not cloud.is_dense:
        keep = np.ones(len(points), dtype=bool)
        for name in points.dtype.names:
            if points.dtype[name].kind == "f":
                keep &= ~np.isnan(points[name])
        points = points[keep]
    if uvs is not None:
        index = uvs if isinstance(uvs, np.ndarray) else np.fromiter(uvs, int)
        if index.dtype != bool and index.size and (index.max() >= len(points) or index.min() < -len(points)):
            raise CloudIndexError(f"uvs index out of range for a cloud of {len(points)} points")
        points = points[index]
    if reshape_organized_cloud and cloud.height > 1:
        if points.size != cloud.width * cloud.height:
            raise InputError(
                f"cannot reshape {points.size} points to the organised (width, height) = "
                f"({cloud.width}, {cloud.height}); do not combine reshape_organized_cloud with skip_nans or uvs"
            )
        points = points.reshape(cloud.width, cloud.height)
    return points


def read_points_numpy(
    cloud: PointCloud2,
    field_names: list[str] | None = None,
    skip_nans: bool = False,
    uvs: Iterable | None = None,
    reshape_organized_cloud: bool = False,
) -> np.ndarray:
    """Like :func:`read_points`, as an unstructured array ``(N, F)`` (or ``(W, H, F)``).

    All read fields must share one datatype (e.g. x, y, z FLOAT32).
    """
    points = read_points(cloud, field_names, skip_nans, uvs, reshape_organized_cloud)
    kinds = {points.dtype[name] for name in points.dtype.names}
    if len(kinds) > 1:
        raise CloudAssertionError(
            f"fields {list(points.dtype.names)} have different datatypes {sorted(map(str, kinds))}; "
            "use read_points() or pass field_names of one datatype"
        )
    return structured_to_unstructured(points)


def read_points_list(
    cloud: PointCloud2,
    field_names: list[str] | None = None,
    skip_nans: bool = False,
    uvs: Iterable | None = None,
) -> list[NamedTuple]:
    """Like :func:`read_points`, as a list of namedtuples ``Point(x=..., ...)`` (slow; for small clouds)."""
    points = read_points(cloud, field_names, skip_nans, uvs)
    Point = namedtuple("Point", points.dtype.names, rename=True)
    return [Point._make(p) for p in points.tolist()]


def create_cloud(
    header: Header,
    fields: Iterable[PointField],
    points: Iterable,
    point_step: int | None = None,
) -> PointCloud2:
    """A PointCloud2 (host byte order, ``is_dense`` False) holding ``points``.

    :param points: a structured array whose dtype equals
        ``dtype_from_fields(fields, point_step)``, an unstructured array
        ``(N, F)`` or ``(W, H, F)`` when all fields share one datatype, or an
        iterable of per-point tuples in field order. A 2-D structured array
        ``(W, H)`` makes an organised cloud of width W and height H.
    :param point_step: bytes per point; default a structured array's itemsize
        (so padded arrays keep their padding), else the end of the last field.
    :raises CloudAssertionError: dtype and fields disagree, mixed datatypes in
        an unstructured array, or more than 2 dimensions of points.
    """
    fields = list(fields)
    structured = isinstance(points, np.ndarray) and points.dtype.names is not None
    if point_step is None and structured:
        point_step = points.dtype.itemsize
    dtype = dtype_from_fields(fields, point_step)
    points = _structured(points, fields, dtype)
    if points.ndim > 2:
        raise CloudAssertionError(
            f"points have {points.ndim} dimensions; an organised cloud has at most 2 (width, height)"
        )
    width = points.shape[0] if points.ndim else 1
    height = points.shape[1] if points.ndim == 2 else 1
    data = array.array("B")
    data.frombytes(np.ascontiguousarray(points).reshape(-1).view(np.uint8))
    cloud = PointCloud2(
        header=header,
        height=height,
        width=width,
        is_dense=False,
        is_bigendian=sys.byteorder != "little",
        fields=fields,
        point_step=dtype.itemsize,
        row_step=dtype.itemsize * width,
    )
    # Assigning an array.array skips the per-byte checks the constructor would run.
    cloud.data = data
    return cloud


def _structured(points: Iterable, fields: list[PointField], dtype: np.dtype) -> np.ndarray:
    """``points`` as a structured array of ``dtype`` (see :func:`create_cloud`)."""
    if isinstance(points, np.ndarray) and points.dtype.names is not None:
        if points.dtype != dtype:
            raise CloudAssertionError(
                f"the structured array's dtype {points.dtype} does not match the PointFields' {dtype}; "
                "check field order, names, types, offsets and point_step"
            )
        return points
    if isinstance(points, np.ndarray) and len({int(f.datatype) for f in fields}) > 1:
        raise CloudAssertionError(
            "all fields need the same datatype for an unstructured array; pass a structured array for mixed datatypes"
        )
    try:
        if isinstance(points, np.ndarray):
            return unstructured_to_structured(points, dtype=dtype)
        return np.array([tuple(p) for p in points], dtype=dtype)
    except (ValueError, TypeError) as exc:
        raise InputError(f"points do not fit the PointFields {list(dtype.names)}: {exc}") from None


def create_cloud_xyz32(header: Header, points: Iterable) -> PointCloud2:
    """A PointCloud2 with FLOAT32 fields x, y, z (offsets 0, 4, 8) from ``(N, 3)`` points."""
    fields = [
        PointField(name=name, offset=4 * i, datatype=PointField.FLOAT32, count=1) for i, name in enumerate("xyz")
    ]
    return create_cloud(header, fields, points)


def xyz_from_cloud(cloud: PointCloud2, *, skip_nans: bool = True) -> np.ndarray:
    """Coordinates ``(N, 3)`` float64 of a PointCloud2, in its frame and units (metres for ROS).

    Reads FLOAT32 or FLOAT64 fields x, y, z at any offsets, point_step,
    row_step padding and byte order without copying the other fields; the
    message is not modified. Rows are flattened row-major (``v * width + u``).

    :param skip_nans: drop points with a non-finite coordinate (NaN holes of
        organised clouds), whatever ``is_dense`` claims.
    :raises InputError: no x, y or z field, a non-float x/y/z, or sizes that
        do not add up.
    """
    dtype, buf, height, width, stride = _layout(cloud)
    names = dtype.names or ()
    missing = [c for c in "xyz" if c not in names]
    if missing:
        raise InputError(f"PointCloud2 has no field {'/'.join(missing)}; its fields are {list(names)}")
    columns = []
    for c in "xyz":
        fdt, offset = dtype.fields[c][:2]
        if fdt.kind != "f":
            raise InputError(f"PointCloud2 field {c!r} is {fdt.name}; x, y, z must be FLOAT32 or FLOAT64")
        # (height, width) strided view of one coordinate in the message buffer: no copy.
        columns.append(
            np.ndarray((height, width), dtype=fdt, buffer=buf, offset=offset, strides=(stride, dtype.itemsize))
            if height * width else np.zeros((height, width), dtype=fdt)
        )
    if skip_nans:
        keep = np.isfinite(columns[0])
        keep &= np.isfinite(columns[1])
        keep &= np.isfinite(columns[2])
        if not keep.all():
            # Masking each 1-D column is much faster than masking rows of an (N, 3) array.
            columns = [col[keep] for col in columns]
    out = np.empty(columns[0].shape + (3,), dtype=np.float64)
    for k, col in enumerate(columns):
        out[..., k] = col
    return out.reshape(-1, 3)
