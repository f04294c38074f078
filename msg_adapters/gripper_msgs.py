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
as its scale.
"""
from __future__ import annotations

import numpy as np
from geometry_msgs.msg import Pose, PoseArray
from scipy.spatial.transform import Rotation
from std_msgs.msg import Header
from visualization_msgs.msg import Marker, MarkerArray

from t2g_core.grasp_set import GraspSet
from t2g_core.gripper import GripperConfig, GripperGrasps
from t2g_core.gripper.shape import gripper_parts

__all__ = ["FINGER_RGBA", "PALM_RGBA", "gripper_markers", "gripper_pose_array"]

FINGER_RGBA = (0.15, 0.45, 0.95, 0.9)
PALM_RGBA = (0.25, 0.25, 0.30, 0.9)


def _valid(grasps: GraspSet) -> tuple[GripperGrasps, np.ndarray]:
    """The set's gripper grasps (none when it has none) and the ranks of the valid ones."""
    grip = grasps.gripper
    if grip is None:
        return GripperGrasps(np.zeros((0, 4, 4)), np.zeros(0), np.zeros(0, bool), np.zeros(0, object),
                             np.zeros(0, bool)), np.zeros(0, dtype=np.int64)
    return grip, grip.ranks


def _pose(position, quat_xyzw) -> Pose:
    pose = Pose()
    pose.position.x, pose.position.y, pose.position.z = (float(v) for v in position)
    pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = (float(v) for v in quat_xyzw)
    return pose


def gripper_pose_array(grasps: GraspSet, header: Header) -> PoseArray:
    """The valid gripper grasps' frames, best ranked first (empty when the set has none)."""
    grip, ranks = _valid(grasps)
    positions, quats = grip.positions_quaternions()
    return PoseArray(header=header, poses=[_pose(positions[r], quats[r]) for r in ranks])


def gripper_markers(grasps: GraspSet, header: Header, config: GripperConfig = GripperConfig()) -> MarkerArray:
    """The valid gripper grasps as boxes (see the module docstring)."""
    grip, ranks = _valid(grasps)
    markers = [Marker(header=header, ns="gripper", id=0, action=Marker.DELETEALL)]
    for r in ranks:
        pose, rot = grip.poses[r], grip.poses[r][:3, :3]
        quat = Rotation.from_matrix(rot).as_quat()
        for k, (centre, size) in enumerate(gripper_parts(float(grip.widths[r]), config)):
            m = Marker(header=header, ns="gripper", id=3 * int(r) + k, type=Marker.CUBE, action=Marker.ADD)
            m.pose = _pose(pose[:3, 3] + rot @ centre, quat)
            m.scale.x, m.scale.y, m.scale.z = (float(v) for v in size)
            m.color.r, m.color.g, m.color.b, m.color.a = PALM_RGBA if k == 2 else FINGER_RGBA
            markers.append(m)
    return MarkerArray(markers=markers)
