"""GraspSet -> ROS messages (JointState, PoseArray, DiagnosticArray) and the ``grasps/result`` JSON.

Pure conversions: no node, no ``rclpy.init``. Every message gets the header it
is given (the node passes the input cloud's), so all positions stay in the
cloud's frame, in metres. Hand meshes as markers are in :mod:`msg_adapters.grasp_markers`.

The ``grasps/result`` JSON is the one of INTERFACES.md::

    {"request_id", "prompt", "part", "category", "frame_id", "stamp": {"sec", "nanosec"},
     "ok", "error", "timings": {stage: s},
     "grasps": [{"rank", "pose": [48], "betas": [10], "transl": [3], "fingers": [5],
                 "wrist_pose": {"position": [3], "orientation_xyzw": [4]}, "scores": {...},
                 "gripper": {"valid", "status", "width", "part_confidence",
                             "pose": {"position": [3], "orientation_xyzw": [4]}}}],
     "gripper": {"max_width", "finger_depth", "palm_offset", "min_part_confidence", ...}}

The per-grasp and the top-level ``gripper`` are there when the pipeline made gripper grasps
(``GraspSet.gripper``; the top-level one is the gripper they were made for); its PoseArray
and markers are in :mod:`msg_adapters.gripper_msgs`.
"""
from __future__ import annotations

import json
from typing import Any, Mapping

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Pose, PoseArray
from sensor_msgs.msg import JointState
from std_msgs.msg import Header

from msg_adapters.joint_names import DEFAULT_PREFIX, NUM_DOF, hand_joint_names
from t2g_core.errors import InputError
from t2g_core.grasp_set import GraspSet, json_value
from t2g_core.hand.base import NUM_POSE

__all__ = [
    "LEVELS",
    "MAX_ECHOED_PROMPT",
    "diagnostic_array",
    "error_result",
    "grasp_result",
    "joint_state",
    "pose_array",
    "pose_msg",
    "pose_from_joint_state",
    "result_json",
    "stamp_dict",
]

#: Diagnostic levels by name.
LEVELS = {"OK": DiagnosticStatus.OK, "WARN": DiagnosticStatus.WARN, "ERROR": DiagnosticStatus.ERROR}
#: Longer prompts are cut to this many characters when echoed in a result.
MAX_ECHOED_PROMPT = 2000


def _check_rank(grasps: GraspSet, rank: int) -> int:
    if not 0 <= int(rank) < len(grasps):
        raise InputError(f"rank {rank} is out of range: the grasp set has {len(grasps)} grasps")
    return int(rank)


def joint_state(grasps: GraspSet, header: Header, *, rank: int = 0, prefix: str = DEFAULT_PREFIX) -> JointState:
    """The grasp of ``rank`` (0 = best) as a JointState: 48 axis-angle components in radians,
    then the translation in metres (names and convention: :mod:`msg_adapters.joint_names`).
    Velocities and efforts are left empty."""
    g = _check_rank(grasps, rank)
    positions = np.concatenate([grasps.pose[g], grasps.transl[g]]).astype(np.float64)
    return JointState(header=header, name=hand_joint_names(prefix), position=positions.tolist())


def pose_from_joint_state(msg: JointState, prefix: str = DEFAULT_PREFIX) -> tuple[np.ndarray, np.ndarray]:
    """(pose (48,) radians, transl (3,) metres) from a JointState named as :func:`joint_state` names it.

    Names may come in any order and other joints may be present.
    :raises InputError: a hand joint is missing, or names and positions differ in length.
    """
    names, positions = list(msg.name), np.asarray(msg.position, dtype=np.float64)
    if len(names) != len(positions):
        raise InputError(f"JointState has {len(names)} names but {len(positions)} positions")
    index = {name: i for i, name in enumerate(names)}
    wanted = hand_joint_names(prefix)
    missing = [name for name in wanted if name not in index]
    if missing:
        raise InputError(
            f"JointState lacks {len(missing)} of the {NUM_DOF} hand joints with prefix {prefix!r}, "
            f"e.g. {missing[0]!r}"
        )
    values = positions[[index[name] for name in wanted]]
    return values[:NUM_POSE], values[NUM_POSE:]


def pose_msg(position, quat_xyzw) -> Pose:
    """A Pose from a position (3,) m and a unit quaternion (x, y, z, w)."""
    pose = Pose()
    pose.position.x, pose.position.y, pose.position.z = (float(v) for v in position)
    pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = (float(v) for v in quat_xyzw)
    return pose


def pose_array(grasps: GraspSet, header: Header) -> PoseArray:
    """Wrist poses of all grasps, ranked: position = wrist joint (m), orientation = the
    hand's global rotation as a unit quaternion (x, y, z, w)."""
    positions, quats = grasps.wrist_poses()
    return PoseArray(header=header, poses=[pose_msg(p, q) for p, q in zip(positions, quats)])


def _kv_text(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def diagnostic_array(
    header: Header, level: str, message: str, values: Mapping[str, Any], *, name: str = "t2g_grasp_node"
) -> DiagnosticArray:
    """One DiagnosticStatus: ``level`` "OK", "WARN" or "ERROR"; ``values`` become key-values
    (floats with 6 significant digits, None as an empty string)."""
    if level not in LEVELS:
        raise InputError(f"diagnostic level {level!r}; choose one of {', '.join(LEVELS)}")
    status = DiagnosticStatus(
        level=LEVELS[level],
        name=name,
        message=message,
        values=[KeyValue(key=str(k), value=_kv_text(v)) for k, v in values.items()],
    )
    return DiagnosticArray(header=header, status=[status])


def stamp_dict(stamp: Time) -> dict[str, int]:
    """``{"sec", "nanosec"}`` of a builtin_interfaces/Time."""
    return {"sec": int(stamp.sec), "nanosec": int(stamp.nanosec)}


def grasp_result(grasps: GraspSet, *, request_id: str, frame_id: str, stamp: Time) -> dict[str, Any]:
    """The ``ok: true`` result of a request, grasps ranked best first (see the module docstring)."""
    body = grasps.to_dict()
    return {
        "request_id": request_id,
        "prompt": body["prompt"],
        "part": body["part"],
        "category": body["category"],
        "frame_id": frame_id,
        "stamp": stamp_dict(stamp),
        "ok": True,
        "error": None,
        "timings": body["timings"],
        "grasps": body["grasps"],
        **({"gripper": body["gripper"]} if "gripper" in body else {}),
    }


def error_result(
    *, request_id: str, prompt: str, frame_id: str, stamp: Time, error: str,
    timings: Mapping[str, float] | None = None,
) -> dict[str, Any]:
    """The ``ok: false`` result of a failed request: no grasps, ``error`` says why.
    The prompt is echoed cut to :data:`MAX_ECHOED_PROMPT` characters."""
    return {
        "request_id": request_id,
        "prompt": prompt[:MAX_ECHOED_PROMPT],
        "part": None,
        "category": None,
        "frame_id": frame_id,
        "stamp": stamp_dict(stamp),
        "ok": False,
        "error": error,
        "timings": {k: json_value(float(v)) for k, v in (timings or {}).items()},
        "grasps": [],
    }


def result_json(result: Mapping[str, Any]) -> str:
    """Strict JSON text of a result (no NaN or Infinity tokens)."""
    return json.dumps(result, allow_nan=False, ensure_ascii=False)
