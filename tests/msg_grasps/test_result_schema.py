"""docs/result.schema.json (JSON Schema draft 2020-12) accepts what the result builders make and
rejects results that break the contract (no ROS graph needed; the node's own output: tests/ros_nodes)."""
import copy
import json
from pathlib import Path

import jsonschema
import pytest

from msg_adapters.grasp_msgs import error_result, grasp_result, result_json

from .test_gripper_msgs import _with_gripper

SCHEMA = json.loads((Path(__file__).parents[2] / "docs" / "result.schema.json").read_text())
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)


def _ok(grasps, header) -> dict:
    """A result as it goes on the wire: built, then serialised and read back."""
    return json.loads(result_json(grasp_result(grasps, request_id="t2g_grasp_node-1", frame_id=header.frame_id,
                                               stamp=header.stamp)))


def test_the_schema_is_valid_draft_2020_12():
    assert SCHEMA["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


def test_ok_error_and_gripper_results_are_valid(grasps, header):
    VALIDATOR.validate(_ok(grasps, header))
    VALIDATOR.validate(_ok(_with_gripper(), header))
    failed = error_result(request_id="t2g_grasp_node-2", prompt="x" * 5000, frame_id="cam", stamp=header.stamp,
                          error="no cloud received", timings={"total": 0.1})
    VALIDATOR.validate(json.loads(result_json(failed)))


def test_the_gripper_a_result_was_made_for_is_in_it(header):
    from dataclasses import asdict

    from t2g_core.gripper import GripperConfig

    gs = _with_gripper()
    assert "gripper" not in _ok(gs, header)  # not recorded: not claimed
    gs.gripper.config = GripperConfig(max_width=0.14, finger_depth=0.06, palm_offset=0.05)
    res = _ok(gs, header)
    VALIDATOR.validate(res)
    assert res["gripper"]["max_width"] == 0.14 and res["gripper"]["min_part_confidence"] == 0.6
    assert res["gripper"] == json.loads(json.dumps({k: list(v) if isinstance(v, tuple) else v
                                                    for k, v in asdict(gs.gripper.config).items()}))
    assert _ok(gs.top(2), header)["gripper"] == res["gripper"]  # the best few keep it
    bad = copy.deepcopy(res)
    bad["gripper"]["max_width"] = -1.0
    assert not VALIDATOR.is_valid(bad)


def test_more_properties_per_grasp_and_at_the_top_are_allowed(grasps, header):
    res = _ok(grasps, header)
    res["grasps"][0]["new_grasp_field"] = {"anything": [1, 2]}
    res["grasps"][1]["gripper"] = {"valid": True, "status": "ok", "width": 0.04, "extra": 1,
                                   "pose": {"position": [0, 0, 0], "orientation_xyzw": [0, 0, 0, 1]}}
    res["new_top_field"] = 3
    VALIDATOR.validate(res)


@pytest.mark.parametrize("breakage", [
    lambda r: r.pop("frame_id"),
    lambda r: r["grasps"][0].pop("wrist_pose"),
    lambda r: r["grasps"][0]["pose"].pop(),
    lambda r: r["grasps"][0]["fingers"].__setitem__(0, 2),
    lambda r: r["grasps"][0]["wrist_pose"]["orientation_xyzw"].pop(),
    lambda r: r["stamp"].__setitem__("nanosec", 10**9),
    lambda r: r.__setitem__("ok", False),  # a failed result with grasps and no error
    lambda r: r.__setitem__("grasps", []),  # an ok result without grasps
    lambda r: r["grasps"][0]["scores"].__setitem__("score", [1.0]),
])
def test_results_that_break_the_contract_are_rejected(grasps, header, breakage):
    res = copy.deepcopy(_ok(grasps, header))
    breakage(res)
    assert not VALIDATOR.is_valid(res)
