"""grasps/gripper_poses and grasps/gripper_markers from t2g-grasp-node in its own process (real rclpy,
real pipeline): the cloud's frame and stamp, only valid gripper grasps, in the result's rank order."""
from __future__ import annotations

import itertools

import numpy as np
import pytest
from geometry_msgs.msg import PoseArray
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from scipy.spatial.transform import Rotation
from std_msgs.msg import Header
from visualization_msgs.msg import Marker, MarkerArray

from msg_adapters.cdr import from_cdr
from msg_adapters.point_cloud2 import create_cloud_xyz32

pytestmark = pytest.mark.ros
NODE = "t2g_grasp_node"
POSES, MARKERS = "/grasps/gripper_poses", "/grasps/gripper_markers"
LATCHED = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
# Enough optimisation for the hands to touch the handle, so that some gripper grasps are valid.
SETTINGS = {"num_grasps": 6, "diffusion_steps": 10, "opt_iterations": 60, "seed": 0, "cloud_qos": "reliable",
            "max_cloud_age_s": 2.0, "cloud_wait_timeout_s": 10.0}
PROMPT = "grasp the handle of the mug"
_stamps = itertools.count(300)


@pytest.fixture(scope="module")
def graph(ros, tmp_path_factory):
    g = ros.Graph(tmp_path_factory.mktemp("gripper_topics"))
    try:
        g.start("node", ros.module_cmd("t2g_ros.grasp_node", *ros.param_args(SETTINGS)))
        g.wait_for_log("node", "ready", timeout=180)
        yield g
    finally:
        g.close()


@pytest.fixture(scope="module")
def probe(ros, graph):
    class GripperProbe(ros.Probe):
        OUTPUTS = {**ros.Probe.OUTPUTS, POSES[1:]: (PoseArray, LATCHED), MARKERS[1:]: (MarkerArray, LATCHED)}

    p = GripperProbe(graph.domain_id, reliable_clouds=True)
    try:
        p.wait_matched(("object_cloud", "grasp_prompt"), ("/grasps/result", POSES, MARKERS), (NODE,))
        yield p
    finally:
        p.close()


def _cloud(points, frame_id: str):
    header = Header(frame_id=frame_id)
    header.stamp.sec, header.stamp.nanosec = next(_stamps), 7
    return create_cloud_xyz32(header, points)


@pytest.mark.parametrize("frame_id", ["cam_optical", "wrist_camera"])
def test_gripper_topics_follow_the_cloud_and_the_ranking(probe, object_points, frame_id):
    before = {t: probe.count(t) for t in (POSES, MARKERS)}
    cloud = _cloud(object_points["mug"], frame_id)
    res = probe.ask(PROMPT, cloud=cloud, timeout=120)
    assert res["ok"] is True, res["error"]
    poses = probe.wait(POSES, before[POSES] + 1)[-1]
    markers = from_cdr(probe.wait(MARKERS, before[MARKERS] + 1)[-1], MarkerArray)  # the probe takes them raw
    stamp = (cloud.header.stamp.sec, cloud.header.stamp.nanosec)
    for header in (poses.header, *[m.header for m in markers.markers]):
        assert (header.frame_id, header.stamp.sec, header.stamp.nanosec) == (frame_id, *stamp)

    grippers = [g["gripper"] for g in res["grasps"]]
    valid_ranks = [g["rank"] for g, grip in zip(res["grasps"], grippers) if grip["valid"]]
    assert valid_ranks, f"no valid gripper grasp among {[grip['status'] for grip in grippers]}"
    assert valid_ranks == sorted(valid_ranks)
    # the PoseArray: the valid gripper grasps of the result, best ranked first
    assert len(poses.poses) == len(valid_ranks)
    for pose, rank in zip(poses.poses, valid_ranks):
        want = grippers[rank]["pose"]
        np.testing.assert_allclose([pose.position.x, pose.position.y, pose.position.z], want["position"], atol=1e-9)
        got = Rotation.from_quat([pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w])
        assert (got.inv() * Rotation.from_quat(want["orientation_xyzw"])).magnitude() < 1e-6
        # the gripper closes near the cloud: its centre within 3 cm of some point
        assert np.linalg.norm(object_points["mug"] - want["position"], axis=1).min() < 0.03
    # the markers: a DELETEALL, then two fingers and a palm per valid grasp, ids 3 * rank + k
    assert markers.markers[0].action == Marker.DELETEALL
    boxes = markers.markers[1:]
    assert [m.id for m in boxes] == [3 * r + k for r in valid_ranks for k in range(3)]
    assert all(m.type == Marker.CUBE and m.ns == "gripper" for m in boxes)
    for r, (left, right, palm) in zip(valid_ranks, zip(boxes[0::3], boxes[1::3], boxes[2::3])):
        gap = np.linalg.norm([right.pose.position.x - left.pose.position.x, right.pose.position.y - left.pose.position.y,
                              right.pose.position.z - left.pose.position.z]) - left.scale.x
        assert gap == pytest.approx(grippers[r]["width"], abs=1e-6)
        assert palm.scale.x > left.scale.x
