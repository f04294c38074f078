"""The grasp node (its own process, over DDS) and ``t2g bag run`` (a real bag, replayed by the CLI)
answer the same cloud, prompt and seed with the same result JSON, timings aside, and the same status."""
from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest
from diagnostic_msgs.msg import DiagnosticArray
from rosbags.rosbag2 import Reader
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import String

from msg_adapters.cdr import from_cdr

pytestmark = pytest.mark.ros
ROOT = Path(__file__).parents[2]
# Node parameter -> the `t2g bag run` flag of the same setting.
SETTINGS = {"num_grasps": ("--num", 2), "diffusion_steps": ("--diffusion-steps", 4),
            "opt_iterations": ("--opt-iterations", 3), "candidates_per_grasp": ("--candidates-per-grasp", 2),
            "seed": ("--seed", 0)}
NODE_PARAMS = {name: value for name, (_, value) in SETTINGS.items()}
T2G = [sys.executable, "-c", "from t2g_core.cli import main; raise SystemExit(main())"]


def _demo_bag(out: Path) -> Path:
    spec = importlib.util.spec_from_file_location("make_demo_bag", ROOT / "scripts" / "make_demo_bag.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.write_demo_bag(out, prompt_delay_s=0.5)


def _messages(bag: Path) -> dict[str, list[bytes]]:
    with Reader(bag) as reader:
        out: dict[str, list[bytes]] = {}
        for conn, _, raw in reader.messages():
            out.setdefault(conn.topic, []).append(bytes(raw))
    return out


def _status(arr: DiagnosticArray) -> tuple:
    """Level, name, message and values of a status, without the timings."""
    (st,) = arr.status
    values = {kv.key: kv.value for kv in st.values if kv.key not in ("latency_s", "max_callback_delay_ms")}
    return st.level, st.name, st.message, values


def test_node_and_bag_run_give_the_same_result(ros, tmp_path):
    bag = _demo_bag(tmp_path / "in")
    g = ros.Graph(tmp_path)
    try:
        g.start("node", ros.module_cmd("t2g_ros.grasp_node", *ros.param_args(
            {**NODE_PARAMS, "cloud_qos": "reliable", "max_cloud_age_s": 60.0})))
        flags = [str(x) for flag, value in SETTINGS.values() for x in (flag, value)]
        replay = g.start("replay", [*T2G, "bag", "run", str(bag), "--out", str(tmp_path / "out"), *flags])
        assert replay.wait(600) == 0, g.log("replay")
        written = _messages(tmp_path / "out")
        (raw_result,) = written["/grasps/result"]
        replayed = json.loads(from_cdr(raw_result, String).data)
        assert replayed["ok"] is True, replayed["error"]
        # The cloud the replay chose, by its stamp; the node gets that same message.
        clouds = [from_cdr(raw, PointCloud2) for raw in written["/object_cloud"]]
        cloud = next(c for c in clouds if (c.header.stamp.sec, c.header.stamp.nanosec)
                     == (replayed["stamp"]["sec"], replayed["stamp"]["nanosec"]))
        (raw_prompt,) = written["/grasp_prompt"]

        g.wait_for_log("node", "ready", timeout=300)
        probe = ros.Probe(g.domain_id, reliable_clouds=True)
        try:
            probe.wait_matched(("object_cloud", "grasp_prompt"), ("/grasps/result", "/grasps/status"),
                               ("t2g_grasp_node",))
            live = probe.ask(from_cdr(raw_prompt, String).data, cloud=cloud, timeout=300)
            _, live_status = probe.status_of(live["request_id"])
        finally:
            probe.close()
    finally:
        g.close()

    assert live["ok"] is True, live["error"]
    assert live.pop("timings") and replayed.pop("timings")
    assert live == replayed
    (raw_status,) = written["/grasps/status"]
    assert _status(DiagnosticArray(status=[live_status])) == _status(from_cdr(raw_status, DiagnosticArray))
