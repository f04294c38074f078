"""Parallel-jaw gripper grasps from hand grasps (a Franka-Hand-like gripper by default).

Pose convention (every module here, the result JSON and the ROS topics): a
(4, 4) homogeneous transform in the cloud's frame, metres, whose origin is the
centre between the two finger contacts, x the closing axis (from the thumb's
contact towards the other fingers' contacts), z the approach direction
(from the palm towards the object) and y = z x x.
"""
from t2g_core.gripper.collision import collision_free, gripper_boxes
from t2g_core.gripper.config import GripperConfig
from t2g_core.gripper.convert import HandContacts, gripper_from_contacts, gripper_grasps, hand_contacts, jaw_span
from t2g_core.gripper.grasps import STATUSES, GripperGrasps
from t2g_core.gripper.shape import gripper_mesh, gripper_parts

__all__ = [
    "STATUSES",
    "GripperConfig",
    "GripperGrasps",
    "HandContacts",
    "collision_free",
    "gripper_boxes",
    "gripper_from_contacts",
    "gripper_grasps",
    "gripper_mesh",
    "gripper_parts",
    "hand_contacts",
    "jaw_span",
]
