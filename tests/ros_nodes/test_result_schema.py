"""What a real t2g-grasp-node process publishes on grasps/result matches docs/result.schema.json
(JSON Schema draft 2020-12), for a request that succeeds and for ones that fail."""
from __future__ import annotations

import itertools
import json
from pathlib import Path

import jsonschema
import pytest
from std_msgs.msg import Header, String

from msg_adapters.point_cloud2 import create_cloud_xyz32

pytestmark = pytest.mark.ros
NODE = "t2g_grasp_node"
SCHEMA = json.loads((Path(__file__).parents[2] / "docs" / "result.schema.json").read_text())
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)
_stamps = itertools.count(500)


def _reject_constant(name: str):
    raise AssertionError(f"grasps/result holds {name}, which is not JSON")


@pytest.fixture(scope="module")
def probe(ros, tmp_path_factory):
    graph = ros.Graph(tmp_path_factory.mktemp("result_schema"))
    p = None
    try:
        graph.start("node", ros.module_cmd("t2g_ros.grasp_node", *ros.param_args({
            **ros.FAST, "cloud_qos": "reliable", "max_cloud_age_s": 30.0, "cloud_wait_timeout_s": 2.0})))
        graph.wait_for_log("node", "ready", timeout=180)
        p = ros.Probe(graph.domain_id, reliable_clouds=True)
        p.wait_matched(("object_cloud", "grasp_prompt"), ("/grasps/result", "/grasps/status"), (NODE,))
        yield p
    finally:
        if p is not None:
            p.close()
        graph.close()


def _result(probe, prompt: str, points=None) -> dict:
    """The raw grasps/result text of one request, parsed strictly (no NaN or Infinity), and schema-checked."""
    n = probe.count("/grasps/result")
    if points is not None:
        header = Header(frame_id="camera_depth_optical_frame")
        header.stamp.sec, header.stamp.nanosec = next(_stamps), 7
        probe.send_cloud(create_cloud_xyz32(header, points))
    probe.pubs["grasp_prompt"].publish(String(data=prompt))
    text = probe.wait("/grasps/result", n + 1, timeout=120)[n].data
    result = json.loads(text, parse_constant=_reject_constant)
    errors = sorted(VALIDATOR.iter_errors(result), key=lambda e: list(e.path))
    assert not errors, "\n".join(f"{list(e.path)}: {e.message}" for e in errors)
    return result


def test_a_good_result_matches_the_schema(probe, object_points):
    res = _result(probe, "grasp the handle of the mug", object_points["mug"])
    assert res["ok"] is True and len(res["grasps"]) == 2 and res["frame_id"] == "camera_depth_optical_frame"
    assert [g["rank"] for g in res["grasps"]] == [0, 1]


def test_failed_results_match_the_schema(probe):
    empty = _result(probe, "   ")
    binary = _result(probe, "\x00\x01")
    for res in (empty, binary):
        assert res["ok"] is False and res["error"] and res["grasps"] == []
