"""A reply publishes the result first, its grasp outputs in OUTPUTS order as they are made, the status last."""
import inspect
import json

from msg_adapters.grasp_request import OUTPUTS, RESULT, STATUS, GraspReply, RequestOptions, failure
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


def test_a_failed_reply_yields_the_result_and_the_status_only(header):
    reply = failure("r2", "grasp the handle", header, "no cloud")
    assert [t for t, _ in reply.outputs(0.1, "grasp_node")] == [RESULT, STATUS]
