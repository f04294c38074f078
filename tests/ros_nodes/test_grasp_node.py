"""t2g-grasp-node in its own process with the real pipeline; one process serves the module in any
test order (the SIGINT test stops it, and a test after it, if any, starts another).

The node subscribes clouds reliable here (``cloud_qos:=reliable``), so that
no cloud is lost (a 10M-point cloud never arrives best effort); every cloud
has its own stamp, and each result must carry the stamp of the cloud sent
with its prompt. t2g-launch's tests cover the default sensor-data QoS.
"""
from __future__ import annotations

import contextlib
import itertools
import json
import math
import os
import re
import signal
import time
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import PointCloud2, PointField
from scipy.spatial.transform import Rotation
from std_msgs.msg import Header, String
from visualization_msgs.msg import Marker, MarkerArray

from msg_adapters.cdr import from_cdr
from msg_adapters.point_cloud2 import create_cloud

from msg_adapters.point_cloud2 import create_cloud_xyz32

pytestmark = pytest.mark.ros
NODE = "t2g_grasp_node"
DEFAULT_FRAME = "t2g_default_frame"
# A generous wait after the prompt: a reliable cloud is acknowledged before its callback runs.
TIMING = {"max_cloud_age_s": 2.0, "cloud_wait_timeout_s": 10.0}
NUM = 2  # num_grasps of the node (ros.FAST)
_stamps = itertools.count(100)
PROMPT = "grasp the handle of the mug"
SCHEMA = jsonschema.Draft202012Validator(
    json.loads((Path(__file__).parents[2] / "docs" / "result.schema.json").read_text()))


@contextlib.contextmanager
def _node_graph(ros, tmp: Path):
    """A grasp node with this module's parameters, ready, and a probe matched to it."""
    assert ros.FAST["num_grasps"] == NUM
    g = ros.Graph(tmp)
    try:
        g.start("node", ros.module_cmd("t2g_ros.grasp_node", *ros.param_args({
            **ros.FAST, **TIMING, "default_frame_id": DEFAULT_FRAME, "cloud_qos": "reliable"})))
        g.wait_for_log("node", "ready", timeout=180)
        p = ros.Probe(g.domain_id, reliable_clouds=True)
        try:
            p.wait_matched(("object_cloud", "grasp_prompt"),
                           ("/grasps/result", "/grasps/status", "/grasps/joint_states", "/grasps/poses",
                            "/grasps/markers"), (NODE,))
            yield g, p
        finally:
            p.close()
    finally:
        g.close()


@pytest.fixture(scope="module")
def served(ros, tmp_path_factory):
    node = ros.Served(lambda: _node_graph(ros, tmp_path_factory.mktemp("grasp_node")))
    yield node
    node.discard()


def _cloud(points, frame_id: str = "cam_optical", fields: list[PointField] | None = None):
    """A cloud with a stamp of its own (sec counts up, nanosec 5); x, y, z FLOAT32 unless ``fields``."""
    header = Header(frame_id=frame_id)
    header.stamp.sec, header.stamp.nanosec = next(_stamps), 5
    return create_cloud_xyz32(header, points) if fields is None else create_cloud(header, fields, points)


def _xyz_fields(datatype: int, size: int) -> list[PointField]:
    return [PointField(name=n, offset=size * i, datatype=datatype, count=1) for i, n in enumerate("xyz")]


def _values(status: DiagnosticStatus) -> dict[str, str]:
    return {kv.key: kv.value for kv in status.values}


def test_good_request_publishes_every_output_with_the_cloud_header(probe, object_points):
    counts = {t: probe.count(t) for t in ("/grasps/joint_states", "/grasps/poses", "/grasps/markers")}
    cloud = _cloud(object_points["mug"])
    sec = cloud.header.stamp.sec
    res = probe.ask(PROMPT, cloud=cloud)
    assert res["ok"] is True, res["error"]
    assert re.fullmatch(rf"{NODE}-\d+", res["request_id"])
    assert (res["frame_id"], res["stamp"]) == ("cam_optical", {"sec": sec, "nanosec": 5})
    assert (res["part"], res["category"]) == ("handle", "mug")
    assert len(res["grasps"]) == NUM
    g0 = res["grasps"][0]
    assert (len(g0["pose"]), len(g0["betas"]), len(g0["transl"]), len(g0["fingers"])) == (48, 10, 3, 5)
    assert {"penetration_cm", "contact_part"} <= set(g0["scores"])
    assert res["timings"]

    joints, poses, raw = (probe.wait_stamped(t, counts[t], (sec, 5))
                          for t in ("/grasps/joint_states", "/grasps/poses", "/grasps/markers"))
    markers = from_cdr(raw, MarkerArray)
    for header in (joints.header, poses.header, *[m.header for m in markers.markers]):
        assert (header.frame_id, header.stamp.sec, header.stamp.nanosec) == ("cam_optical", sec, 5)
    assert joints.name[0] == "rh_wrist_rx" and len(joints.name) == 51
    np.testing.assert_allclose(joints.position[:48], g0["pose"])
    assert len(poses.poses) == NUM
    np.testing.assert_allclose([poses.poses[0].position.x, poses.poses[0].position.y, poses.poses[0].position.z],
                               g0["wrist_pose"]["position"])
    assert markers.markers[0].action == Marker.DELETEALL
    hands = [m for m in markers.markers if m.ns == "grasps" and m.action == Marker.ADD]
    assert [m.id for m in hands] == list(range(NUM))
    assert all(len(m.points) > 0 and len(m.points) % 3 == 0 for m in hands)

    arr, status = probe.status_of(res["request_id"])
    assert status.level == DiagnosticStatus.OK and status.name == NODE
    assert arr.header.frame_id == "cam_optical"
    values = _values(status)
    assert values["num_grasps"] == str(NUM) and values["error"] == ""
    assert float(values["latency_s"]) > 0 and math.isfinite(float(values["max_callback_delay_ms"]))


BAD_CLOUDS = {
    "empty cloud": (lambda pts: _cloud(np.zeros((0, 3))), r"empty"),
    "all NaN": (lambda pts: _cloud(np.full((500, 3), np.nan)), r"NaN"),
    "no x/y/z": (lambda pts: _cloud(pts, fields=[PointField(name=n, offset=4 * i, datatype=PointField.FLOAT32, count=1)
                                                 for i, n in enumerate("abc")]), r"no field x/y/z"),
    "integer x/y/z": (lambda pts: _cloud((pts * 1000).astype(np.int16), fields=_xyz_fields(PointField.INT16, 2)),
                      r"FLOAT32 or FLOAT64"),
    "10M points": (lambda pts: _cloud(np.zeros((10_000_000, 3), dtype=np.float32)), r"max_points"),
    "50 m object": (lambda pts: _cloud(pts * 500.0), r"spans \d+"),
}
BAD_PROMPTS = {
    "empty prompt": ("", r"empty"),
    "100 kB prompt": ("grasp the handle of the mug " * 3700, r"characters long"),
    # Not NUL: ROS strings end at the first NUL, so the node would see an empty prompt.
    "binary prompt": ("grasp \x1b\x07 the \ufffd\ufffd handle", r"control or binary"),
    "unknown part": ("grasp the wheel of the mug", r"wheel.*names no part of a mug; its parts are"),
}


@pytest.mark.parametrize("case", list(BAD_CLOUDS))
def test_bad_clouds_get_an_error_result(probe, object_points, case):
    make, pattern = BAD_CLOUDS[case]
    cloud = make(object_points["mug"])
    res = probe.ask(PROMPT, cloud=cloud)
    assert res["stamp"]["sec"] == cloud.header.stamp.sec, "the result is not for the cloud sent"
    _assert_failed(probe, res, pattern)


@pytest.mark.parametrize("case", list(BAD_PROMPTS))
def test_bad_prompts_get_an_error_result(probe, object_points, case):
    prompt, pattern = BAD_PROMPTS[case]
    res = probe.ask(prompt, cloud=_cloud(object_points["mug"]))
    _assert_failed(probe, res, pattern)


def _assert_failed(probe, res: dict, pattern: str) -> None:
    assert res["ok"] is False and res["grasps"] == []
    assert re.search(pattern, res["error"]), res["error"]
    _, status = probe.status_of(res["request_id"])
    assert status.level == DiagnosticStatus.ERROR and _values(status)["error"] == res["error"]


def _reject_constant(name: str):
    raise AssertionError(f"grasps/result holds {name}, which is not JSON")


def _schema_checked(probe, prompt: str, cloud=None) -> dict:
    """The raw grasps/result text of one request, parsed strictly (no NaN or Infinity) and checked
    against docs/result.schema.json (JSON Schema draft 2020-12)."""
    n = probe.count("/grasps/result")
    if cloud is not None:
        probe.send_cloud(cloud)
    probe.pubs["grasp_prompt"].publish(String(data=prompt))
    result = json.loads(probe.wait("/grasps/result", n + 1, timeout=120)[n].data, parse_constant=_reject_constant)
    errors = sorted(SCHEMA.iter_errors(result), key=lambda e: list(e.path))
    assert not errors, "\n".join(f"{list(e.path)}: {e.message}" for e in errors)
    return result


def test_a_failed_request_clears_the_latched_grasps(probe, object_points):
    """After a good request, a failed one leaves no stale grasps on the latched topics: each gets
    an empty message with the failed request's header."""
    assert probe.ask(PROMPT, cloud=_cloud(object_points["mug"]))["ok"] is True
    topics = ("/grasps/joint_states", "/grasps/poses", "/grasps/gripper_poses", "/grasps/markers",
              "/grasps/gripper_markers")
    counts = {t: probe.count(t) for t in topics}
    cloud = _cloud(object_points["mug"])
    res = probe.ask("grasp the wheel of the mug", cloud=cloud)
    assert res["ok"] is False
    stamp = (cloud.header.stamp.sec, 5)
    joints, poses, gripper_poses, *markers = (probe.wait_stamped(t, counts[t], stamp) for t in topics)
    assert not joints.name and not joints.position and not poses.poses and not gripper_poses.poses
    for raw in markers:
        assert [m.action for m in from_cdr(raw, MarkerArray).markers] == [Marker.DELETEALL]


def test_good_and_failed_results_match_the_schema(probe, object_points):
    res = _schema_checked(probe, PROMPT, _cloud(object_points["mug"], frame_id="camera_depth_optical_frame"))
    assert res["ok"] is True and len(res["grasps"]) == NUM and res["frame_id"] == "camera_depth_optical_frame"
    assert [g["rank"] for g in res["grasps"]] == list(range(NUM))
    for prompt in ("   ", "\x00\x01"):
        res = _schema_checked(probe, prompt)
        assert res["ok"] is False and res["error"] and res["grasps"] == []


def test_still_serving_after_bad_input(graph, probe, object_points):
    res = probe.ask(PROMPT, cloud=_cloud(object_points["mug"]))
    assert res["ok"] is True, res["error"]
    assert graph.procs["node"].poll() is None
    assert "Traceback" not in graph.log("node")


def test_a_cloud_bigger_than_the_pipeline_takes_is_subsampled(probe, object_points):
    rng = np.random.default_rng(0)
    big = np.repeat(object_points["mug"], 600, axis=0) + rng.normal(scale=1e-4, size=(2048 * 600, 3))
    res = probe.ask(PROMPT, cloud=_cloud(big))  # 1.2M points: above the pipeline's 1M, below max_points
    assert res["ok"] is True, res["error"]


def test_cloud_without_frame_id_gets_the_default(graph, probe, object_points):
    res = probe.ask(PROMPT, cloud=_cloud(object_points["mug"], frame_id=""))
    assert res["ok"] is True, res["error"]
    assert res["frame_id"] == DEFAULT_FRAME
    assert "no frame_id" in graph.log("node")


def _taken(graph, since: int, prompt: str) -> None:
    """Until the node's worker has taken a request for ``prompt`` (logged after ``since``)."""
    graph.wait_for_log("node", f": prompt {prompt!r}", timeout=30, since=since)


def test_waits_for_a_fresh_cloud_else_fails(graph, probe, object_points):
    assert all(r.successful for r in probe.set_params(NODE, {"max_cloud_age_s": 0, "cloud_wait_timeout_s": 0.3}))
    try:
        res = probe.ask(PROMPT)  # the last cloud is older than the prompt: wait 0.3 s, then fail
        assert res["ok"] is False
        assert res["error"].startswith("no point cloud received on /object_cloud within"), res["error"]
        assert "QoS" not in res["error"]  # every publisher on the topic matches
        assert probe.set_params(NODE, {"cloud_wait_timeout_s": 10.0})[0].successful
        n, mark = probe.count("/grasps/result"), graph.mark("node")
        probe.pubs["grasp_prompt"].publish(String(data=PROMPT))
        _taken(graph, mark, PROMPT)  # the request waits for a cloud
        probe.send_cloud(_cloud(object_points["mug"], "late_cloud"))
        res = probe.json_at("/grasps/result", n)
        assert res["ok"] is True and res["frame_id"] == "late_cloud", res["error"]
    finally:
        probe.set_params(NODE, TIMING)


def test_a_cloud_publisher_of_another_qos_is_named_in_the_error(graph, probe):
    """A best-effort camera while the node subscribes reliable: the clouds never arrive, and the
    error says why and what to set."""
    camera = probe.node.create_publisher(PointCloud2, "/object_cloud", qos_profile_sensor_data)
    assert all(r.successful for r in probe.set_params(NODE, {"max_cloud_age_s": 0, "cloud_wait_timeout_s": 0.3}))
    try:
        _wait_until(lambda: len(probe.node.get_publishers_info_by_topic("/object_cloud")) == 2,
                    "the probe does not see its second cloud publisher")
        time.sleep(0.5)  # discovery reaches the node's graph cache too
        res = probe.ask(PROMPT)
        assert res["ok"] is False
        assert re.search(r"1 publisher\(s\) on /object_cloud offer a QoS this node cannot match \(Best effort "
                         r"publisher and reliable subscription\); set cloud_qos to match them \(now reliable",
                         res["error"]), res["error"]
    finally:
        probe.node.destroy_publisher(camera)
        probe.set_params(NODE, {"max_cloud_age_s": TIMING["max_cloud_age_s"],
                                "cloud_wait_timeout_s": TIMING["cloud_wait_timeout_s"]})


def test_a_newer_prompt_supersedes_a_pending_one(graph, probe, object_points):
    # The first request waits for a cloud, so the worker is busy while two more prompts come.
    assert all(r.successful for r in probe.set_params(NODE, {"max_cloud_age_s": 0.0, "cloud_wait_timeout_s": 10.0,
                                                            "queue_size": 1}))
    try:
        n, mark = probe.count("/grasps/result"), graph.mark("node")
        poses = probe.count("/grasps/poses")
        probe.pubs["grasp_prompt"].publish(String(data=f"{PROMPT} #0"))
        _taken(graph, mark, f"{PROMPT} #0")
        for i in (1, 2):
            probe.pubs["grasp_prompt"].publish(String(data=f"{PROMPT} #{i}"))
        # #2 pushed #1 out: its answer comes at once, so #2 is pending before the cloud is sent.
        superseded = probe.json_at("/grasps/result", n)
        assert superseded["prompt"] == f"{PROMPT} #1" and superseded["ok"] is False
        assert superseded["error"] == "superseded by a newer prompt"
        probe.status_of(superseded["request_id"])  # its last output: nothing else of it is on the way
        assert probe.count("/grasps/poses") == poses  # the last answer's grasps stay up
        probe.send_cloud(_cloud(object_points["mug"]))
        # Request ids count prompts. The latched result topic keeps only the newest result, so a
        # subscriber may miss #0's when #2's follows at once; every status arrives (a deeper history).
        k = int(superseded["request_id"].rsplit("-", 1)[1])
        first, last = f"{NODE}-{k - 1}", f"{NODE}-{k + 1}"
        assert probe.result_of(last)["prompt"] == f"{PROMPT} #2"
        for request_id, level in ((first, DiagnosticStatus.OK), (superseded["request_id"], DiagnosticStatus.WARN),
                                  (last, DiagnosticStatus.OK)):
            _, status = probe.status_of(request_id, timeout=60)
            assert status.level == level, (request_id, status.message)
    finally:
        probe.set_params(NODE, TIMING)


def test_back_to_back_prompts_each_get_their_outputs_in_order(graph, probe, object_points):
    """Three prompts at once (a queue of three): the worker takes each next one while the publisher
    thread still sends the one before; every request still gets one status, in the order asked,
    and the last one's outputs are all published."""
    assert all(r.successful for r in probe.set_params(NODE, {"queue_size": 3}))
    try:
        probe.send_cloud(_cloud(object_points["mug"]))
        n_status, n_markers = probe.count("/grasps/status"), probe.count("/grasps/markers")
        for i in range(3):
            probe.pubs["grasp_prompt"].publish(String(data=f"{PROMPT} #{i}"))
        statuses = probe.wait("/grasps/status", n_status + 3, timeout=120)[n_status:]
        values = [{kv.key: kv.value for kv in arr.status[0].values} for arr in statuses]
        ids = [int(v["request_id"].rsplit("-", 1)[1]) for v in values]
        assert ids == sorted(ids) and len(set(ids)) == 3, ids
        assert all(arr.status[0].level == DiagnosticStatus.OK for arr in statuses)
        last = probe.result_of(values[-1]["request_id"])
        assert last["ok"] and last["prompt"] == f"{PROMPT} #2"
        assert probe.count("/grasps/markers") >= n_markers + 1  # latched: at least the newest
    finally:
        probe.set_params(NODE, {"queue_size": 1})


REFUSED = [  # (name, value, reason pattern)
    ("num_grasps", 0, r"out of range"),
    ("diffusion_steps", 101, r"out of range"),
    ("marker_color_by", "size", r"must be one of rank, score"),
    ("max_cloud_age_s", -1.0, r"out of range|must be in"),
    ("cloud_wait_timeout_s", -2, r"must be in"),  # an integer for a float: checked by the node
    ("cloud_wait_timeout_s", "soon", r"must be a number"),
    ("default_frame_id", "  ", r"must not be empty"),
    ("hand", "mano", r"read-only"),
    ("seed", "seven", r"(?i)type"),
    ("gravity", [0.0, 0.0, 0.0], r"gravity must be a non-zero"),
    ("top_up", "no", r"(?i)type"),
    ("dorsal_weight", -1.0, r"out of range|must be in"),
    ("gravity", [0.0, -1.0], r"gravity must be a list of 3 numbers"),
    # fine alone, impossible with the default palm offset (0.045 m): the palm past the fingertips
    ("gripper_finger_depth", 0.02, r"palm_offset .* must lie between 0 and finger_depth"),
]


POSES, MARKERS = "/grasps/gripper_poses", "/grasps/gripper_markers"
# Enough optimisation for the hands to touch the handle, so that some gripper grasps are valid.
GRIPPER_SETTINGS = {"num_grasps": 6, "diffusion_steps": 10, "opt_iterations": 60}


@pytest.mark.parametrize("frame_id", ["cam_optical", "wrist_camera"])
def test_gripper_topics_follow_the_cloud_and_the_ranking(ros, probe, object_points, frame_id):
    """grasps/gripper_poses and grasps/gripper_markers: the cloud's frame and stamp, only valid gripper
    grasps, in the result's rank order."""
    assert all(r.successful for r in probe.set_params(NODE, GRIPPER_SETTINGS))
    try:
        before = {t: probe.count(t) for t in (POSES, MARKERS)}
        cloud = _cloud(object_points["mug"], frame_id=frame_id)
        res = probe.ask(PROMPT, cloud=cloud, timeout=120)
        assert res["ok"] is True, res["error"]
        stamp = (cloud.header.stamp.sec, cloud.header.stamp.nanosec)
        poses = probe.wait_stamped(POSES, before[POSES], stamp)
        markers = from_cdr(probe.wait_stamped(MARKERS, before[MARKERS], stamp), MarkerArray)  # the probe takes them raw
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
            ends = [[m.pose.position.x, m.pose.position.y, m.pose.position.z] for m in (left, right)]
            gap = np.linalg.norm(np.subtract(ends[1], ends[0])) - left.scale.x
            assert gap == pytest.approx(grippers[r]["width"], abs=1e-6)
            assert palm.scale.x > left.scale.x
    finally:
        probe.set_params(NODE, {k: ros.FAST[k] for k in GRIPPER_SETTINGS})


def test_the_gripper_parameters_reach_the_gripper_grasps(probe, object_points):
    """A gripper that opens no wider than its 5 mm grasp margin takes nothing, and the node serves on."""
    assert all(r.successful for r in probe.set_params(NODE, {"gripper_max_width": 0.005}))
    try:
        res = probe.ask(PROMPT, cloud=_cloud(object_points["mug"]))
        assert res["ok"] is True, res["error"]
        assert res["gripper"]["max_width"] == pytest.approx(0.005)  # the result says which gripper
        statuses = {g["gripper"]["status"] for g in res["grasps"]}
        assert not any(g["gripper"]["valid"] for g in res["grasps"]) and "too_wide" in statuses, statuses
    finally:
        probe.set_params(NODE, {"gripper_max_width": 0.08})
    assert probe.ask(PROMPT + " (after)", cloud=_cloud(object_points["mug"]))["ok"] is True


@pytest.mark.parametrize("name,value,pattern", REFUSED, ids=[f"{n}={v!r}" for n, v, _ in REFUSED])
def test_run_time_parameter_changes_are_validated(probe, name, value, pattern):
    (result,) = probe.set_params(NODE, {name: value})
    assert not result.successful
    assert re.search(pattern, result.reason), result.reason


def test_accepted_parameter_changes_take_effect(probe, object_points):
    results = probe.set_params(NODE, {"num_grasps": 3, "max_cloud_age_s": 5, "marker_color_by": "score",
                                      "top_up": False})
    assert all(r.successful for r in results), [r.reason for r in results]
    try:
        res = probe.ask(PROMPT, cloud=_cloud(object_points["mug"]))
        assert res["ok"] is True and len(res["grasps"]) == 3 and "top_up" not in res["timings"]
    finally:
        probe.set_params(NODE, {"num_grasps": NUM, **TIMING, "marker_color_by": "rank", "top_up": True})


def test_serves_on_after_its_inference_process_is_killed(graph, probe, object_points, pid_alive):
    child = int(re.search(r"by inference process (\d+)", graph.log("node")).group(1))
    os.kill(child, signal.SIGKILL)
    _wait_until(lambda: _reapable(child), f"inference process {child} still exiting after SIGKILL")
    # A new inference process loads the models and answers (minutes on a loaded CI machine).
    res = probe.ask(PROMPT, cloud=_cloud(object_points["mug"]), timeout=300.0)
    assert res["ok"] is True, res["error"]
    assert graph.procs["node"].poll() is None
    restarted = int(re.findall(r"by inference process (\d+)", graph.log("node"))[-1])
    assert restarted != child and pid_alive(restarted)  # the log names the new process


def test_sigint_during_a_request_stops_the_node_and_its_inference_process(served, object_points, pid_alive):
    graph, probe = served.get()
    try:
        _sigint_during_a_request(graph, probe, object_points, pid_alive)
    finally:
        served.discard()  # stopped: a later test starts a new node


def _sigint_during_a_request(graph, probe, object_points, pid_alive) -> None:
    child = int(re.findall(r"by inference process (\d+)", graph.log("node"))[-1])
    assert probe.set_params(NODE, {"num_grasps": 64, "opt_iterations": 1000})[0].successful  # a long request
    probe.send_cloud(_cloud(object_points["mug"]))
    idle_ticks, mark = _cpu_ticks(child), graph.mark("node")
    probe.pubs["grasp_prompt"].publish(String(data=PROMPT))
    _taken(graph, mark, PROMPT)
    _wait_until(lambda: _cpu_ticks(child) > idle_ticks, "the inference process does not compute")  # running
    assert graph.stop("node", signal.SIGINT) == 0
    assert "Traceback" not in graph.log("node")
    _wait_until(lambda: not pid_alive(child), "the inference process outlived the node")


def _proc_stat(pid: int) -> list[str] | None:
    """Fields of /proc/PID/stat after the command name (state first); None when the process is gone."""
    try:
        return open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    except FileNotFoundError:
        return None


def _reapable(pid: int) -> bool:
    """Gone, or a zombie whose threads have all exited (its parent can reap it now)."""
    fields = _proc_stat(pid)
    try:
        return fields is None or (fields[0] == "Z" and len(os.listdir(f"/proc/{pid}/task")) == 1)
    except FileNotFoundError:
        return True


def _cpu_ticks(pid: int) -> int:
    """User + system CPU time of a live process, in clock ticks."""
    fields = _proc_stat(pid)
    assert fields is not None, f"process {pid} is gone"
    return int(fields[11]) + int(fields[12])


def _wait_until(condition, failure: str, timeout: float = 10.0) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, failure
        time.sleep(0.02)


def test_a_bad_start_parameter_stops_with_a_message(ros, tmp_path):
    g = ros.Graph(tmp_path)
    try:
        proc = g.start("bad", ros.module_cmd("t2g_ros.grasp_node", "-p", "marker_color_by:=size"))
        assert proc.wait(120) == 2
        assert "marker_color_by must be one of rank, score" in g.log("bad")
    finally:
        g.close()
