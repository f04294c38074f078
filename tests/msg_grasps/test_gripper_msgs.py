"""Gripper grasps in the result JSON, as a PoseArray and as box markers (no ROS graph needed)."""
import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from visualization_msgs.msg import Marker

from msg_adapters.grasp_msgs import grasp_result, result_json
from msg_adapters.gripper_msgs import FINGER_RGBA, PALM_RGBA, gripper_markers, gripper_markers_cdr, gripper_pose_array
from t2g_core.gripper import GripperConfig, GripperGrasps, gripper_parts

from .conftest import make_grasps


def _with_gripper(num: int = 4):
    gs = make_grasps(num)
    rots = Rotation.from_euler("xyz", np.arange(num * 3).reshape(num, 3) * 0.3)
    poses = np.repeat(np.eye(4)[None], num, axis=0)
    poses[:, :3, :3] = rots.as_matrix()
    poses[:, :3, 3] = np.arange(num * 3).reshape(num, 3) * 0.01
    status = np.array(["ok", "collision", "ok", "no_contact"][:num], dtype=object)
    poses[status == "no_contact"] = np.nan
    widths = np.array([0.03, 0.05, 0.07, np.nan][:num])
    gs.gripper = GripperGrasps(poses, widths, status == "ok", status, status != "no_contact")
    return gs


def test_result_json_has_a_gripper_entry_per_grasp(header):
    gs = _with_gripper()
    res = json.loads(result_json(grasp_result(gs, request_id="r", frame_id=header.frame_id, stamp=header.stamp)))
    entries = [g["gripper"] for g in res["grasps"]]
    assert [e["valid"] for e in entries] == [True, False, True, False]
    assert [e["status"] for e in entries] == ["ok", "collision", "ok", "no_contact"]
    assert entries[0]["width"] == pytest.approx(0.03) and entries[3]["width"] is None
    np.testing.assert_allclose(entries[2]["pose"]["position"], gs.gripper.poses[2, :3, 3])
    quat = Rotation.from_quat(entries[2]["pose"]["orientation_xyzw"])
    np.testing.assert_allclose(quat.as_matrix(), gs.gripper.poses[2, :3, :3], atol=1e-9)
    assert entries[3]["pose"] is None  # no contact pair: no pose (null, never NaN)


def test_result_json_without_gripper_grasps_has_no_entry(grasps, header):
    res = grasp_result(grasps, request_id="r", frame_id=header.frame_id, stamp=header.stamp)
    assert all("gripper" not in g for g in res["grasps"])


def test_pose_array_holds_the_valid_ones_ranked(header):
    gs = _with_gripper()
    msg = gripper_pose_array(gs, header)
    assert msg.header.frame_id == header.frame_id and msg.header.stamp == header.stamp
    assert len(msg.poses) == 2
    for pose, rank in zip(msg.poses, (0, 2)):
        np.testing.assert_allclose([pose.position.x, pose.position.y, pose.position.z], gs.gripper.poses[rank, :3, 3])
        q = [pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w]
        np.testing.assert_allclose(Rotation.from_quat(q).as_matrix(), gs.gripper.poses[rank, :3, :3], atol=1e-9)
    assert gripper_pose_array(make_grasps(), header).poses == []


def test_markers_are_two_fingers_and_a_palm_per_valid_grasp(header):
    gs = _with_gripper()
    msg = gripper_markers(gs, header)
    assert msg.markers[0].action == Marker.DELETEALL
    boxes = msg.markers[1:]
    assert [m.id for m in boxes] == [0, 1, 2, 6, 7, 8]  # 3 * rank + part
    assert all(m.type == Marker.CUBE and m.ns == "gripper" and m.header.frame_id == header.frame_id for m in boxes)
    cfg = GripperConfig()
    for m in boxes:
        rank, k = divmod(m.id, 3)
        centre, size = gripper_parts(gs.gripper.widths[rank], cfg)[k]
        pose = gs.gripper.poses[rank]
        np.testing.assert_allclose([m.pose.position.x, m.pose.position.y, m.pose.position.z],
                                   pose[:3, 3] + pose[:3, :3] @ centre, atol=1e-9)
        np.testing.assert_allclose([m.scale.x, m.scale.y, m.scale.z], size)
        q = [m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z, m.pose.orientation.w]
        np.testing.assert_allclose(Rotation.from_quat(q).as_matrix(), pose[:3, :3], atol=1e-9)
        assert (m.color.r, m.color.g, m.color.b) == pytest.approx((PALM_RGBA if k == 2 else FINGER_RGBA)[:3])
    # the fingers' inner faces lie the grasp width apart along the closing axis
    left, right = boxes[0], boxes[1]
    gap = np.linalg.norm(np.subtract([right.pose.position.x, right.pose.position.y, right.pose.position.z],
                                     [left.pose.position.x, left.pose.position.y, left.pose.position.z]))
    assert gap - cfg.finger_thickness == pytest.approx(gs.gripper.widths[0])


def test_marker_bytes_decode_to_the_message_rclpy_builds(header):
    from geometry_msgs.msg import Pose
    from visualization_msgs.msg import MarkerArray

    from msg_adapters.cdr import from_cdr, to_cdr

    gs = _with_gripper()
    cfg = GripperConfig()
    expected = [Marker(header=header, ns="gripper", id=0, action=Marker.DELETEALL)]
    expected[0].pose.orientation.w = 1.0
    for r in gs.gripper.ranks:
        pose = gs.gripper.poses[r]
        q = Rotation.from_matrix(pose[:3, :3]).as_quat()
        for k, (centre, size) in enumerate(gripper_parts(gs.gripper.widths[r], cfg)):
            m = Marker(header=header, ns="gripper", id=3 * int(r) + k, type=Marker.CUBE, action=Marker.ADD)
            p = pose[:3, 3] + pose[:3, :3] @ centre
            m.pose = Pose()
            m.pose.position.x, m.pose.position.y, m.pose.position.z = (float(v) for v in p)
            m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z, m.pose.orientation.w = (float(v) for v in q)
            m.scale.x, m.scale.y, m.scale.z = (float(v) for v in size)
            m.color.r, m.color.g, m.color.b, m.color.a = PALM_RGBA if k == 2 else FINGER_RGBA
            expected.append(m)
    reference = to_cdr(MarkerArray(markers=expected))
    # through rclpy's serialiser, so float32 colours are rounded alike on both sides
    assert from_cdr(gripper_markers_cdr(gs, header), MarkerArray) == from_cdr(reference, MarkerArray)
    assert len(gripper_markers_cdr(gs, header)) == len(reference)
    assert [m.action for m in gripper_markers(make_grasps(), header).markers] == [Marker.DELETEALL]


def test_a_request_draws_the_gripper_it_was_given(header):
    from msg_adapters.cdr import from_cdr
    from msg_adapters.grasp_request import GraspReply, RequestOptions
    from visualization_msgs.msg import MarkerArray

    gs = _with_gripper()
    result = grasp_result(gs, request_id="r", frame_id=header.frame_id, stamp=header.stamp)
    opts = RequestOptions(gripper_finger_depth=0.09, gripper_palm_offset=0.07)
    outputs = dict(GraspReply("r", header, result, "OK", "", gs, opts).outputs(0.1, "node"))
    boxes = from_cdr(outputs["grasps/gripper_markers"], MarkerArray).markers[1:]
    finger, palm = boxes[0], boxes[2]
    assert finger.scale.z == pytest.approx(0.09)  # the long fingers asked for, not the default 0.054
    # the palm sits palm_offset behind the grasp centre, along the approach axis (the pose's z)
    pose = gs.gripper.poses[0]
    back = pose[:3, :3].T @ (np.array([palm.pose.position.x, palm.pose.position.y, palm.pose.position.z])
                             - pose[:3, 3])
    assert back[2] == pytest.approx(-0.07 - 0.5 * GripperConfig().palm_size[2])
