#!/usr/bin/env python3
"""Load test of t2g-grasp-node: clouds at 30 Hz and prompts at 5 Hz for 60 s, then a few prompts
one at a time.

    .venv/bin/python scripts/bench_ros_load.py [--duration 60] [--json out.json] [-p num_grasps:=20 ...]

Starts the node in its own process and ROS domain, publishes from this
process, and reports:

- crashed: whether the node died (target: no);
- rss_mb: the node's resident memory (with its inference process) after its first result and at the end,
  and the growth between them (target < 50 MB); samples every 10 s and their trend (MB per minute,
  a least-squares slope: a leak shows there, warm-up hardly);
- results: every prompt answered (ok, superseded by a newer prompt, or
  failed), none left unanswered;
- max_callback_delay_ms: the worst executor delay the node's own timer saw,
  from its status messages (target < 50 ms), and the p50/p95 of the worst
  delay between consecutive statuses;
- latency_s: prompt-to-result time over ROS against the pipeline's own time
  (the sum of the result's timings) per result, p50 and p95. Under load the
  ROS time includes waiting in the queue; the sequential phase (one prompt
  at a time) shows the pure overhead (target: p50 within +20 ms); node_overhead is the part
  spent in the node (its status gives its own prompt-to-publish time), the rest is transport.

Prints the numbers and writes them as one JSON object (``--json``).
"""
from __future__ import annotations

import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header, String
from tqdm import tqdm

from msg_adapters.point_cloud2 import create_cloud_xyz32
from t2g_core.bench.synthesis import p50_p95
from t2g_ros import qos

ROOT = Path(__file__).resolve().parents[1]
# The node's profiles with a deeper history: at 5 Hz prompts a result or status that arrives while the
# callback is busy with the one before must wait in the queue, not replace it.
RELIABLE = QoSProfile(depth=100, reliability=qos.RELIABLE.reliability)
RESULTS = QoSProfile(depth=100, reliability=qos.LATCHED.reliability, durability=qos.LATCHED.durability)
TARGETS = {"rss_growth_mb": 50.0, "max_callback_delay_ms": 50.0, "overhead_p50_s": 0.020}


def pipeline_seconds(timings: dict) -> float:
    """The pipeline's own time for a result: its "total" if it gives one, else the sum of stages."""
    return float(timings["total"]) if "total" in timings else float(sum(timings.values()))


def _children(pid: int) -> list[int]:
    out = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        out += [int(c) for c in (task / "children").read_text().split()]
    return out


def _trend(samples: list[tuple[int, float]]) -> float | None:
    """MB per minute: the least-squares slope of the (s, MB) samples, which warm-up after the first
    result moves less than the end-minus-start growth does (None below three samples)."""
    if len(samples) < 3:
        return None
    t, mb = np.array(samples, dtype=np.float64).T
    return float(np.polyfit(t / 60.0, mb, 1)[0])


def _own_rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    return 0.0


def rss_mb(pid: int) -> dict[str, float]:
    """Resident memory in MB (Linux /proc) of the node process, of its descendants (the inference
    process), and both together ("total")."""
    def tree(p: int) -> float:
        return _own_rss_mb(p) + sum(tree(c) for c in _children(p))
    node = _own_rss_mb(pid)
    children = sum(tree(c) for c in _children(pid))
    return {"node": node, "children": children, "total": node + children}


class Client:
    """Publishes clouds and prompts; records results (by prompt text) and statuses."""

    def __init__(self, domain_id: int):
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id, signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node("t2g_bench_client", context=self.context)
        self.clouds = self.node.create_publisher(PointCloud2, "object_cloud", qos.SENSOR_DATA)
        self.prompts = self.node.create_publisher(String, "grasp_prompt", RELIABLE)
        self.lock = threading.Lock()
        self.results: dict[str, tuple[float, dict]] = {}
        self.delays_ms: list[float] = []  # max_callback_delay_ms of each status
        self.node_latency: dict[str, float] = {}  # request_id -> the node's own prompt-to-publish time
        self.node.create_subscription(String, "grasps/result", self._on_result, RESULTS)
        self.node.create_subscription(DiagnosticArray, "grasps/status", self._on_status, RELIABLE)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        threading.Thread(target=self.executor.spin, daemon=True).start()

    def _on_result(self, msg: String) -> None:
        now = time.monotonic()
        res = json.loads(msg.data)
        with self.lock:
            self.results.setdefault(res["prompt"], (now, res))

    def _on_status(self, msg: DiagnosticArray) -> None:
        for st in msg.status:
            values = {kv.key: kv.value for kv in st.values}
            with self.lock:
                if values.get("request_id") and values.get("latency_s"):
                    self.node_latency[values["request_id"]] = float(values["latency_s"])
                if values.get("max_callback_delay_ms"):
                    self.delays_ms.append(float(values["max_callback_delay_ms"]))

    def wait_matched(self, timeout: float = 60.0) -> None:
        deadline = time.monotonic() + timeout
        while min(self.clouds.get_subscription_count(), self.prompts.get_subscription_count()) == 0:
            if time.monotonic() > deadline:
                raise SystemExit("the node's subscriptions did not match within 60 s")
            time.sleep(0.05)
        time.sleep(0.5)

    def answered(self, prompts: list[str]) -> int:
        with self.lock:
            return sum(p in self.results for p in prompts)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def every(hz: float, stop: threading.Event, action) -> threading.Thread:
    """Run ``action(i)`` at ``hz`` on a steady schedule until ``stop`` is set."""
    def run():
        start, i = time.monotonic(), 0
        while not stop.is_set():
            action(i)
            i += 1
            stop.wait(max(0.0, start + i / hz - time.monotonic()))
    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    return thread


def latency(client: Client, sent: dict[str, float]) -> dict:
    """Prompt-to-result seconds over ROS, the pipeline's own, the node's own (prompt received to
    result published, from its status) and the overheads: ROS - pipeline, node - pipeline."""
    ros, own, node = [], [], []
    with client.lock:
        for prompt, t_sent in sent.items():
            if prompt in client.results and client.results[prompt][1]["ok"]:
                t_recv, res = client.results[prompt]
                ros.append(t_recv - t_sent)
                own.append(pipeline_seconds(res["timings"]))
                node.append(client.node_latency.get(res["request_id"], float("nan")))
    ros_a, own_a, node_a = np.array(ros), np.array(own), np.array(node)
    seen = np.isfinite(node_a)
    return {"n": len(ros), "ros": p50_p95(ros), "pipeline": p50_p95(own),
            "overhead": p50_p95(list(ros_a - own_a)),
            "node_overhead": p50_p95(list((node_a - own_a)[seen]))}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=60.0, help="seconds of load (default 60)")
    ap.add_argument("--cloud-hz", type=float, default=30.0)
    ap.add_argument("--prompt-hz", type=float, default=5.0)
    ap.add_argument("--points", type=int, default=20_000, help="points per cloud (default 20,000)")
    ap.add_argument("--sequential", type=int, default=20, help="prompts sent one at a time after the load (default 20)")
    ap.add_argument("-p", "--param", action="append", default=[], metavar="NAME:=VALUE",
                    help="a node parameter, e.g. -p num_grasps:=20 (repeatable)")
    ap.add_argument("--json", type=Path, help="write the report here ('-' for stdout)")
    args = ap.parse_args(argv)

    from t2g_core.data.objects import generate_object
    from t2g_core.geometry.sampling import sample_surface

    points = sample_surface(generate_object("mug", 0), args.points, seed=0).points
    cloud = create_cloud_xyz32(Header(frame_id="camera_depth_optical_frame"), points)

    domain_id = random.SystemRandom().randint(50, 200)
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), PYTHONUNBUFFERED="1")
    log_path = Path(tempfile.mkstemp(prefix="t2g_bench_node_", suffix=".log")[1])
    cmd = [sys.executable, "-m", "t2g_ros.grasp_node", "--ros-args"]
    for p in args.param:
        cmd += ["-p", p]
    with open(log_path, "w") as log:
        node = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, cwd=ROOT)
    client = None
    try:
        deadline = time.monotonic() + 300
        while "ready" not in log_path.read_text():
            if node.poll() is not None or time.monotonic() > deadline:
                raise SystemExit(f"the node did not start:\n{log_path.read_text()}")
            time.sleep(0.2)
        client = Client(domain_id)
        client.wait_matched()

        stop_clouds, stop_prompts = threading.Event(), threading.Event()
        sent: dict[str, float] = {}
        clouds_sent = [0]

        def send_cloud(i: int) -> None:
            cloud.header.stamp = client.node.get_clock().now().to_msg()
            client.clouds.publish(cloud)
            clouds_sent[0] += 1

        def send_prompt(i: int) -> None:
            prompt = f"grasp the handle of the mug (load {i})"
            sent[prompt] = time.monotonic()
            client.prompts.publish(String(data=prompt))

        rss: dict = {"start": None, "end": None, "samples": []}  # samples: (s since start, MB total)
        # Clouds keep coming through the sequential phase, as from a camera.
        cloud_thread = every(args.cloud_hz, stop_clouds, send_cloud)
        prompt_thread = every(args.prompt_hz, stop_prompts, send_prompt)
        crashed = False
        with tqdm(total=int(args.duration), desc="load", unit="s") as bar:
            t0 = time.monotonic()
            while time.monotonic() - t0 < args.duration:
                time.sleep(1.0)
                bar.update(1)
                if node.poll() is not None:
                    crashed = True
                    break
                if rss["start"] is None and client.answered(list(sent)):
                    rss["start"] = rss_mb(node.pid)  # after the first result: model and buffers in place
                if bar.n % 10 == 0:
                    rss["samples"].append((bar.n, round(rss_mb(node.pid)["total"], 1)))
        stop_prompts.set()
        prompt_thread.join(2.0)
        load_prompts = list(sent)
        deadline = time.monotonic() + 120
        while not crashed and client.answered(load_prompts) < len(load_prompts) and time.monotonic() < deadline:
            time.sleep(0.2)
        load_latency = latency(client, sent)

        seq_sent: dict[str, float] = {}
        for i in tqdm(range(0 if crashed else args.sequential), desc="sequential"):
            prompt = f"grasp the handle of the mug (sequential {i})"
            seq_sent[prompt] = time.monotonic()
            client.prompts.publish(String(data=prompt))
            end = time.monotonic() + 120
            while client.answered([prompt]) == 0 and time.monotonic() < end:
                time.sleep(0.01)
        stop_clouds.set()
        cloud_thread.join(2.0)
        crashed = crashed or node.poll() is not None
        if not crashed:
            rss["end"] = rss_mb(node.pid)

        with client.lock:
            outcomes = [client.results[p][1] for p in load_prompts if p in client.results]
            unanswered = [p for p in load_prompts if p not in client.results]
            delays = list(client.delays_ms)
        max_delay = max(delays, default=0.0)
        superseded = sum(r["error"] == "superseded by a newer prompt" for r in outcomes)
        ok = sum(bool(r["ok"]) for r in outcomes)
        report = {
            "duration_s": args.duration, "cloud_hz": args.cloud_hz, "prompt_hz": args.prompt_hz,
            "points_per_cloud": args.points, "node_params": args.param,
            "clouds_sent": clouds_sent[0], "prompts_sent": len(load_prompts),
            "results": {"ok": ok, "superseded": superseded, "failed": len(outcomes) - ok - superseded,
                        "unanswered": len(unanswered), "unanswered_prompts": unanswered[:20]},
            "all_answered": len(outcomes) == len(load_prompts),
            "crashed": crashed,
            "rss_mb": {**rss, "growth": None if rss["start"] is None or rss["end"] is None
                       else rss["end"]["total"] - rss["start"]["total"], "trend_mb_per_min": _trend(rss["samples"])},
            "max_callback_delay_ms": max_delay,
            "callback_delay_ms_per_status": {**p50_p95(delays), "n": len(delays)},
            "latency_s": {"load": load_latency, "sequential": latency(client, seq_sent)},
        }
        overhead = report["latency_s"]["sequential"]["overhead"]["p50"]
        report["targets"] = {
            "no_crash": not crashed,
            "all_answered": report["all_answered"],
            "rss_growth_mb": report["rss_mb"]["growth"] is not None
            and report["rss_mb"]["growth"] < TARGETS["rss_growth_mb"],
            "max_callback_delay_ms": max_delay < TARGETS["max_callback_delay_ms"],
            "overhead_p50_s": overhead is not None and overhead <= TARGETS["overhead_p50_s"],
        }
    finally:
        if client is not None:
            client.close()
        if node.poll() is None:
            node.send_signal(2)
            try:
                node.wait(30)
            except subprocess.TimeoutExpired:
                node.kill()

    text = json.dumps(report, indent=2)
    print(text)
    print(f"node log: {log_path}", file=sys.stderr)
    if args.json and str(args.json) != "-":
        args.json.write_text(text + "\n")
    return 0 if all(report["targets"].values()) else 1


if __name__ == "__main__":
    raise SystemExit(main())
