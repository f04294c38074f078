"""t2g bag run: the demo bag's prompt answered from its cloud, outputs written beside the inputs."""
import json

import pytest
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from msg_adapters.cdr import from_cdr
from t2g_core.errors import InputError
from t2g_core.pipeline import Text2Grasp
from t2g_ros.bag_run import run_bag

FAST = dict(num_grasps=3, diffusion_steps=8, opt_iterations=8)


@pytest.fixture(scope="module")
def pipe():
    return Text2Grasp.from_pretrained()


def test_run_writes_results_with_the_cloud_header(tmp_path, demo_script, bags, pipe):
    bag = demo_script.write_demo_bag(tmp_path / "in")
    summary = run_bag(bag, tmp_path / "out", pipe, **FAST)
    assert summary.requests == 1 and summary.ok == 1
    records, _ = bags.read(tmp_path / "out")
    topics = [r[0] for r in records]
    for t in ("/object_cloud", "/grasp_prompt", "/grasps/result", "/grasps/joint_states", "/grasps/poses",
              "/grasps/markers", "/grasps/status"):
        assert t in topics
    # inputs are copied byte for byte
    inputs, _ = bags.read(bag)
    assert [r for r in records if r[0] in ("/object_cloud", "/grasp_prompt")] == inputs
    res = json.loads(from_cdr(next(r[3] for r in records if r[0] == "/grasps/result"), String).data)
    assert res["ok"] and len(res["grasps"]) == 3 and res["frame_id"] == demo_script.FRAME_ID
    js = from_cdr(next(r[3] for r in records if r[0] == "/grasps/joint_states"), JointState)
    assert js.header.frame_id == demo_script.FRAME_ID and len(js.name) == len(js.position)
    # outputs come after the prompt in bag time
    t_prompt = next(r[2] for r in records if r[0] == "/grasp_prompt")
    assert all(r[2] >= t_prompt for r in records if r[0].startswith("/grasps/"))


def test_the_hold_check_settings_reach_every_grasp(tmp_path, demo_script, bags, pipe):
    bag = demo_script.write_demo_bag(tmp_path / "in")
    held = {}
    for name, down in (("down", None), ("sideways", [1, 0, 0])):  # None: the default, -z
        assert run_bag(bag, tmp_path / name, pipe, hold_check=True, gravity=down, **FAST).ok == 1
        records, _ = bags.read(tmp_path / name)
        res = json.loads(from_cdr(next(r[3] for r in records if r[0] == "/grasps/result"), String).data)
        assert all(g["scores"]["hold_cm"] >= 0.0 for g in res["grasps"]) and "hold" in res["timings"]
        held[name] = sorted(g["scores"]["hold_cm"] for g in res["grasps"])
    assert held["down"] != held["sideways"]  # the same grasps (seed 0), simulated along another gravity
    with pytest.raises(InputError, match="hold_check"):
        run_bag(bag, tmp_path / "out2", pipe, hold_check="yes")
    with pytest.raises(InputError, match="gravity must be a non-zero"):
        run_bag(bag, tmp_path / "out3", pipe, hold_check=True, gravity=(0, 0, 0))


def test_prompt_without_cloud_gives_an_error_result(tmp_path, demo_script, bags, pipe):
    bag = demo_script.write_demo_bag(tmp_path / "in", prompt_delay_s=30.0)  # clouds too old, none after
    summary = run_bag(bag, tmp_path / "out", pipe, **FAST)
    assert summary.failed == 1 and summary.ok == 0
    records, _ = bags.read(tmp_path / "out")
    res = json.loads(from_cdr(next(r[3] for r in records if r[0] == "/grasps/result"), String).data)
    assert res["ok"] is False and res["error"].startswith("no point cloud received on /object_cloud within 1 s before")
    assert res["frame_id"] == demo_script.FRAME_ID  # the latest cloud's header, as the node answers


def test_refuses_an_existing_output(tmp_path, demo_script, pipe):
    bag = demo_script.write_demo_bag(tmp_path / "in")
    (tmp_path / "out").mkdir()
    with pytest.raises(InputError, match="exists"):
        run_bag(bag, tmp_path / "out", pipe, **FAST)


def test_refuses_an_impossible_gripper_before_replaying(tmp_path, demo_script, pipe):
    bag = demo_script.write_demo_bag(tmp_path / "in")
    with pytest.raises(InputError, match="palm_offset"):
        run_bag(bag, tmp_path / "out", pipe, gripper_finger_depth=0.04, **FAST)  # shorter than the palm offset
    assert not (tmp_path / "out").exists()
