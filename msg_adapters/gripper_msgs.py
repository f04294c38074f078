"""Gripper grasps of a GraspSet -> geometry_msgs/PoseArray and visualization_msgs/MarkerArray.

Pure conversions: no node, no ``rclpy.init``. Only valid gripper grasps are
published, in the hand grasps' rank order (best first). Poses follow the
convention of ``t2g_core.gripper``: origin between the finger contacts, x the
closing axis, z the approach towards the object, metres in the header's frame
(the node passes the input cloud's header).

Markers: a DELETEALL first (clears the previous request's grippers), then
per valid grasp three CUBE markers in namespace ``gripper``, ids
``3 * rank + (0, 1, 2)``: the finger on the -x side, the finger on the +x
side (both at the grasp width) and the palm (``t2g_core.gripper.shape``),
each with the grasp's pose composed with the box's offset and the box's size
as its scale. They are written straight to CDR bytes (``gripper_markers_cdr``,
what the node publishes; ``msg_adapters.marker_cdr``), as the hand markers are.
"""
from __future__ import annotations

import numpy as np
from geometry_msgs.msg import PoseArray
from std_msgs.msg import Header
from visualization_msgs.msg import Marker, MarkerArray

from msg_adapters.cdr import from_cdr
from msg_adapters.grasp_msgs import pose_msg
from msg_adapters.marker_cdr import CdrWriter, marker_stamp, write_delete_all, write_marker
from t2g_core.grasp_set import GraspSet
from t2g_core.gripper import GripperConfig, GripperGrasps
from t2g_core.gripper.shape import gripper_parts

__all__ = ["FINGER_RGBA", "PALM_RGBA", "gripper_markers", "gripper_markers_cdr", "gripper_pose_array"]

FINGER_RGBA = (0.15, 0.45, 0.95, 0.9)
PALM_RGBA = (0.25, 0.25, 0.30, 0.9)


def _valid(grasps: GraspSet) -> tuple[GripperGrasps, np.ndarray]:
    """The set's gripper grasps (none when it has none) and the ranks of the valid ones."""
    grip = grasps.gripper
    if grip is None:
        return GripperGrasps(np.zeros((0, 4, 4)), np.zeros(0), np.zeros(0, bool), np.zeros(0, object),
                             np.zeros(0, bool)), np.zeros(0, dtype=np.int64)
    return grip, grip.ranks


def gripper_pose_array(grasps: GraspSet, header: Header) -> PoseArray:
    """The valid gripper grasps' frames, best ranked first (empty when the set has none)."""
    grip, ranks = _valid(grasps)
    positions, quats = grip.positions_quaternions()
    return PoseArray(header=header, poses=[pose_msg(positions[r], quats[r]) for r in ranks])


def gripper_markers_cdr(grasps: GraspSet, header: Header, config: GripperConfig = GripperConfig()) -> bytes:
    """Raw CDR of the MarkerArray of the valid gripper grasps (see the module docstring); publishers
    and bags take the bytes as they are."""
    grip, ranks = _valid(grasps)
    stamp = marker_stamp(header)
    _, quats = grip.positions_quaternions()
    w = CdrWriter()
    w.pack("I", 1 + 3 * len(ranks))
    write_delete_all(w, stamp, "gripper")
    for r in ranks:
        pose = grip.poses[r]
        for k, (centre, size) in enumerate(gripper_parts(float(grip.widths[r]), config)):
            write_marker(w, stamp, ns="gripper", marker_id=3 * int(r) + k, marker_type=Marker.CUBE,
                         action=Marker.ADD, pose=(*(pose[:3, 3] + pose[:3, :3] @ centre), *quats[r]),
                         scale=tuple(float(v) for v in size), color=PALM_RGBA if k == 2 else FINGER_RGBA)
    return bytes(w.buf)


def gripper_markers(grasps: GraspSet, header: Header, config: GripperConfig = GripperConfig()) -> MarkerArray:
    """The same MarkerArray as a message (``gripper_markers_cdr``)."""
    return from_cdr(gripper_markers_cdr(grasps, header, config), MarkerArray)
