"""visualization_msgs/Marker written straight to little-endian CDR bytes (Jazzy's layout).

Building many ``geometry_msgs/Point`` objects and having rclpy serialise them
costs far more than writing the same bytes with numpy; publishers and bags
take the bytes as they are. The writer covers exactly the fields of Jazzy's
Marker (:data:`MARKER_FIELDS`, checked by the tests).
"""
from __future__ import annotations

import struct
from typing import Any

import numpy as np
from visualization_msgs.msg import Marker

__all__ = ["IDENTITY_POSE", "MARKER_FIELDS", "CdrWriter", "delete_all_cdr", "marker_stamp", "write_delete_all",
           "write_marker"]

#: The fields of visualization_msgs/Marker the writer emits, in CDR order.
MARKER_FIELDS = (
    "header", "ns", "id", "type", "action", "pose", "scale", "color", "lifetime", "frame_locked",
    "points", "colors", "texture_resource", "texture", "uv_coordinates", "text", "mesh_resource",
    "mesh_file", "mesh_use_embedded_materials",
)
#: position (x, y, z) m and orientation quaternion (x, y, z, w)
IDENTITY_POSE = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)

_CDR_LE = b"\x00\x01\x00\x00"  # encapsulation header: plain CDR, little endian


class CdrWriter:
    """Little-endian CDR (XCDR1): each primitive aligned to its size from the payload start."""

    def __init__(self) -> None:
        self.buf = bytearray(_CDR_LE)

    def _align(self, n: int) -> None:
        self.buf += bytes(-(len(self.buf) - len(_CDR_LE)) % n)

    def pack(self, fmt: str, *values: Any) -> None:
        self._align(struct.calcsize("<" + fmt[-1]))  # formats here use one type each
        self.buf += struct.pack("<" + fmt, *values)

    def block(self, array: np.ndarray, dtype: str) -> None:
        """A run of primitives (e.g. a sequence of Points as (N, 3) float64)."""
        arr = np.ascontiguousarray(array, dtype=dtype)
        if arr.size:
            self._align(arr.dtype.itemsize)
            self.buf += memoryview(arr).cast("B")  # no intermediate bytes copy

    def string(self, text: str) -> None:
        data = text.encode("utf-8") + b"\x00"
        self.pack("I", len(data))
        self.buf += data

    def header(self, sec: int, nanosec: int, frame_id: str) -> None:
        self.pack("iI", sec, nanosec)
        self.string(frame_id)


def write_marker(
    w: CdrWriter, stamp: tuple[int, int, str], *, ns: str, marker_id: int, marker_type: int, action: int,
    pose: tuple[float, ...] = IDENTITY_POSE, scale: tuple[float, float, float] = (1.0, 1.0, 1.0),
    color=(1.0, 1.0, 1.0, 1.0), points: np.ndarray | None = None, colors: np.ndarray | None = None,
) -> None:
    """One Marker, fields in :data:`MARKER_FIELDS` order: stamp (sec, nanosec, frame_id), pose
    (x, y, z, qx, qy, qz, qw) in metres, color RGBA, points (N, 3) m, colors (N, 4) or None."""
    w.header(*stamp)
    w.string(ns)
    w.pack("iii", marker_id, marker_type, action)
    w.pack("7d", *(float(v) for v in pose))
    w.pack("3d", *scale)
    w.pack("4f", *np.asarray(color, dtype=np.float32).tolist())
    w.pack("iI", 0, 0)  # lifetime 0: until replaced or deleted
    w.pack("?", False)  # frame_locked
    pts = np.zeros((0, 3)) if points is None else points
    w.pack("I", len(pts))
    w.block(pts, "<f8")
    cols = np.zeros((0, 4)) if colors is None else colors
    w.pack("I", len(cols))
    w.block(cols, "<f4")
    w.string("")  # texture_resource
    w.header(0, 0, "")  # texture: sensor_msgs/CompressedImage header, format, data
    w.string("")
    w.pack("I", 0)
    w.pack("I", 0)  # uv_coordinates
    w.string("")  # text
    w.string("")  # mesh_resource
    w.string("")  # mesh_file: filename, data
    w.pack("I", 0)
    w.pack("?", False)  # mesh_use_embedded_materials


def marker_stamp(header: Any) -> tuple[int, int, str]:
    """(sec, nanosec, frame_id) of a std_msgs/Header, as ``write_marker`` takes it."""
    return int(header.stamp.sec), int(header.stamp.nanosec), str(header.frame_id)


def write_delete_all(w: CdrWriter, stamp: tuple[int, int, str], ns: str) -> None:
    """One DELETEALL marker in namespace ``ns``: a display drops what the topic showed before."""
    write_marker(w, stamp, ns=ns, marker_id=0, marker_type=Marker.ARROW, action=Marker.DELETEALL,
                 scale=(0.0, 0.0, 0.0), color=(0.0, 0.0, 0.0, 0.0))


def delete_all_cdr(header: Any, ns: str) -> bytes:
    """Raw CDR of a MarkerArray holding one DELETEALL marker in namespace ``ns``: it clears what the
    display shows of the topic (an answer with nothing to draw)."""
    w = CdrWriter()
    w.pack("I", 1)
    write_delete_all(w, marker_stamp(header), ns)
    return bytes(w.buf)
