"""A reply publishes the result first, its grasp outputs in OUTPUTS order as they are made, the status last."""
import inspect
import json
from dataclasses import replace

from visualization_msgs.msg import Marker, MarkerArray

from msg_adapters.grasp_request import OUTPUTS, RESULT, STATUS, GraspReply, RequestOptions, failure
from msg_adapters.cdr import from_cdr
from msg_adapters.grasp_msgs import grasp_result


def test_a_good_reply_yields_result_outputs_status_in_order(grasps, header):
    result = grasp_result(grasps, request_id="r1", frame_id=header.frame_id, stamp=header.stamp)
    reply = GraspReply("r1", header, result, "OK", "4 grasps", grasps, RequestOptions())
    out = reply.outputs(0.5, "grasp_node")
    assert inspect.isgenerator(out)  # each message is made when it is published
    topic, first = next(out)
    assert topic == RESULT and json.loads(first.data)["request_id"] == "r1"
    rest = [t for t, _ in out]
    order = [o.topic for o in OUTPUTS]
    assert rest[-1] == STATUS and "grasps/markers" in rest and "grasps/joint_states" in rest
    assert [order.index(t) for t in [RESULT] + rest] == sorted(order.index(t) for t in [RESULT] + rest)


def test_a_failed_reply_clears_every_latched_grasp_output(header):
    reply = failure("r2", "grasp the handle", header, "no cloud")
    out = dict(reply.outputs(0.1, "grasp_node"))
    assert list(out) == [o.topic for o in OUTPUTS]  # no latched output keeps an earlier request's grasps
    assert json.loads(out[RESULT].data)["ok"] is False
    for topic in ("grasps/joint_states", "grasps/poses", "grasps/gripper_poses"):
        msg = out[topic]
        assert msg.header == header and not getattr(msg, "name", None) and not getattr(msg, "poses", None)
    for topic, ns in (("grasps/markers", "grasps"), ("grasps/gripper_markers", "gripper")):
        (marker,) = from_cdr(out[topic], MarkerArray).markers
        assert (marker.action, marker.ns, marker.header) == (Marker.DELETEALL, ns, header)


def test_a_superseded_reply_leaves_the_grasp_outputs_alone(header):
    reply = failure("r4", "grasp the handle", header, "superseded by a newer prompt", "WARN", clears=False)
    assert [t for t, _ in reply.outputs(0.1, "grasp_node")] == [RESULT, STATUS]


def test_zero_grasps_publish_an_empty_joint_state(grasps, header):
    none = replace(grasps, pose=grasps.pose[:0], betas=grasps.betas[:0], transl=grasps.transl[:0],
                   fingers=grasps.fingers[:0], vertices=grasps.vertices[:0], joints=grasps.joints[:0],
                   scores={k: v[:0] for k, v in grasps.scores.items()})
    result = grasp_result(none, request_id="r3", frame_id=header.frame_id, stamp=header.stamp)
    out = dict(GraspReply("r3", header, result, "OK", "0 grasps", none, RequestOptions()).outputs(0.1, "node"))
    assert out["grasps/joint_states"].header == header and not out["grasps/joint_states"].name
    assert out["grasps/poses"].poses == []
