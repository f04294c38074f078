"""Hand meshes of a GraspSet as a visualization_msgs/MarkerArray, written straight to CDR bytes.

Layout of the array: a DELETEALL marker first (clears the previous request's
hands), then one TRIANGLE_LIST marker per grasp (namespace ``grasps``, id =
rank, points = the hand's vertices expanded by its faces, metres in the
header's frame, identity pose, scale 1, one colour per marker, lifetime 0,
not frame-locked), then optionally the object cloud as a POINTS marker
(namespace ``object``, id 0) coloured by a part mask.

Why bytes: a hand of the open model has ~6k triangles, so 20 grasps make
~360k marker points. Building that many ``geometry_msgs/Point`` objects and
having rclpy serialise them costs far more CPU per request than writing the
same CDR with numpy. Publishers take the bytes as they
are (``publisher.publish(raw)``); :func:`grasp_markers` deserialises them
into a message for callers who want one. The writer covers exactly the
fields of Jazzy's Marker (:data:`MARKER_FIELDS`, checked by the tests).
"""
from __future__ import annotations

from typing import Any

import numpy as np
from visualization_msgs.msg import Marker, MarkerArray

from msg_adapters.cdr import from_cdr
from msg_adapters.marker_cdr import MARKER_FIELDS, CdrWriter, marker_stamp, write_marker
from t2g_core.errors import InputError
from t2g_core.grasp_set import GraspSet

__all__ = [
    "COLOR_BY",
    "MARKER_FIELDS",
    "MAX_CLOUD_MARKER_POINTS",
    "grasp_colors",
    "grasp_markers",
    "grasp_markers_cdr",
]

COLOR_BY = ("rank", "score")
#: A cloud marker shows at most this many points (an even subsample), to stay light for RViz.
MAX_CLOUD_MARKER_POINTS = 20_000

BEST_RGBA = np.array([0.10, 0.80, 0.20, 0.85], dtype=np.float32)
WORST_RGBA = np.array([0.90, 0.10, 0.10, 0.85], dtype=np.float32)
PART_RGBA = np.array([1.00, 0.55, 0.00, 1.00], dtype=np.float32)
OBJECT_RGBA = np.array([0.60, 0.60, 0.60, 1.00], dtype=np.float32)
CLOUD_POINT_SIZE_M = 0.004
def grasp_colors(grasps: GraspSet, color_by: str = "rank") -> np.ndarray:
    """(G, 4) RGBA float32, best green to worst red.

    ``rank``: evenly by rank. ``score``: by ``scores["score"]`` (the ranking
    key), scaled so the best grasp is green and the one farthest from it red.
    """
    if color_by not in COLOR_BY:
        raise InputError(f"marker colours by {color_by!r}; choose one of {', '.join(COLOR_BY)}")
    n = len(grasps)
    if n == 0:
        return np.zeros((0, 4), dtype=np.float32)
    if color_by == "rank":
        t = np.arange(n) / max(n - 1, 1)
    else:
        if "score" not in grasps.scores:
            raise InputError("colouring markers by score needs scores['score']; colour by rank instead")
        s = np.asarray(grasps.scores["score"], dtype=np.float64)
        gap = np.abs(s - s[0])
        span = gap.max()
        t = gap / span if np.isfinite(span) and span > 0 else np.zeros(n)
    t = t.astype(np.float32)[:, None]
    return (1.0 - t) * BEST_RGBA + t * WORST_RGBA


def _cloud_points(cloud: np.ndarray, part_mask: np.ndarray | None) -> tuple[np.ndarray, np.ndarray | None]:
    """An even subsample of at most MAX_CLOUD_MARKER_POINTS points and their colours (or None)."""
    pts = np.asarray(cloud, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise InputError(f"the cloud for the marker must be (N, 3), got {pts.shape}")
    keep = np.linspace(0, len(pts) - 1, min(len(pts), MAX_CLOUD_MARKER_POINTS)).astype(np.int64)
    if part_mask is None:
        return pts[keep], None
    mask = np.asarray(part_mask, dtype=bool)
    if mask.shape != (len(pts),):
        raise InputError(f"the part mask must be ({len(pts)},) like the cloud, got {mask.shape}")
    return pts[keep], np.where(mask[keep, None], PART_RGBA, OBJECT_RGBA)


def grasp_markers_cdr(
    grasps: GraspSet, header: Any, *, color_by: str = "rank",
    cloud: np.ndarray | None = None, part_mask: np.ndarray | None = None,
) -> bytes:
    """Raw CDR of the MarkerArray described in the module docstring.

    header: a std_msgs/Header (frame_id, stamp). cloud: (N, 3) m in the same
    frame, or None for no object marker; part_mask: (N,) bool, True on the
    prompted part (orange; the rest grey), or None for a grey cloud.
    """
    stamp = marker_stamp(header)
    colors = grasp_colors(grasps, color_by)
    w = CdrWriter()
    w.pack("I", 1 + len(grasps) + (cloud is not None))
    write_marker(w, stamp, ns="grasps", marker_id=0, marker_type=Marker.TRIANGLE_LIST, action=Marker.DELETEALL,
                 color=OBJECT_RGBA)
    faces = np.asarray(grasps.faces, dtype=np.int64).ravel()
    for g in range(len(grasps)):
        write_marker(
            w, stamp, ns="grasps", marker_id=g, marker_type=Marker.TRIANGLE_LIST, action=Marker.ADD,
            color=colors[g], points=np.asarray(grasps.vertices[g])[faces],
        )
    if cloud is not None:
        pts, pt_colors = _cloud_points(cloud, part_mask)
        write_marker(
            w, stamp, ns="object", marker_id=0, marker_type=Marker.POINTS, action=Marker.ADD,
            scale=(CLOUD_POINT_SIZE_M, CLOUD_POINT_SIZE_M, 0.0), color=OBJECT_RGBA, points=pts, colors=pt_colors,
        )
    return bytes(w.buf)


def grasp_markers(
    grasps: GraspSet, header: Any, *, color_by: str = "rank",
    cloud: np.ndarray | None = None, part_mask: np.ndarray | None = None,
) -> MarkerArray:
    """The same MarkerArray as a message (slow for many grasps; publish the bytes instead)."""
    raw = grasp_markers_cdr(grasps, header, color_by=color_by, cloud=cloud, part_mask=part_mask)
    return from_cdr(raw, MarkerArray)
