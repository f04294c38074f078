"""Multi-process ROS test helpers: node processes in a private ROS_DOMAIN_ID per module,
and an in-process probe node that publishes inputs and records every output.

Every wait is bounded; every process is killed in the end.
"""
from __future__ import annotations

import json
import os
import random
import signal
import struct
import subprocess
import sys
import threading
import time
import types
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import JointState, PointCloud2
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray


ROOT = Path(__file__).parents[2]
# Latched as the nodes publish, with a deep history: results that come close together are all kept.
LATCHED = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
# Small settings so a request takes well under a second on two CPU cores.
FAST = {"num_grasps": 2, "diffusion_steps": 4, "opt_iterations": 3, "seed": 0}


def header_stamp(msg) -> tuple[int, int] | None:
    """(sec, nanosec) of a message's header; for a raw MarkerArray (CDR bytes), its first marker's."""
    if isinstance(msg, (bytes, bytearray)):
        # encapsulation (4 bytes), the array's length (uint32), then the first marker's int32 sec, uint32 nanosec
        if len(msg) < 16 or struct.unpack_from("<I", msg, 4)[0] == 0:
            return None
        return struct.unpack_from("<iI", msg, 8)
    return (msg.header.stamp.sec, msg.header.stamp.nanosec)


def module_cmd(module: str, *ros_args: str) -> list[str]:
    """``python -m MODULE --ros-args ...`` (what the console script runs)."""
    return [sys.executable, "-m", module, *(["--ros-args", *ros_args] if ros_args else [])]


def param_args(values: dict[str, Any]) -> list[str]:
    out = []
    for k, v in values.items():
        out += ["-p", f"{k}:={json.dumps(v) if isinstance(v, str) else v}"]
    return out


def private_domain_id() -> int:
    """A ROS domain id from this test process's range (``tests/conftest.py``: one per xdist worker)."""
    lo, hi = map(int, os.environ.get("T2G_TEST_ROS_DOMAINS", "50:200").split(":"))
    return random.SystemRandom().randint(lo, hi)


class Graph:
    """Processes in one private ROS domain, cleaned up at the end."""

    def __init__(self, tmp: Path):
        self.tmp = tmp
        self.domain_id = private_domain_id()
        self.env = dict(os.environ, ROS_DOMAIN_ID=str(self.domain_id), PYTHONUNBUFFERED="1", OMP_NUM_THREADS="1")
        self.env.pop("ROS_AUTOMATIC_DISCOVERY_RANGE", None)
        self.procs: dict[str, subprocess.Popen] = {}

    def start(self, name: str, cmd: list[str]) -> subprocess.Popen:
        with open(self.tmp / f"{name}.log", "w") as log:
            proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=self.env, cwd=ROOT)
        self.procs[name] = proc
        return proc

    def log(self, name: str) -> str:
        return (self.tmp / f"{name}.log").read_text(errors="replace")

    def mark(self, name: str) -> int:
        """The length of a log so far: pass it as ``since`` to wait for what comes after."""
        return len(self.log(name))

    def wait_for_log(self, name: str, text: str, timeout: float = 120.0, since: int = 0) -> None:
        """Until ``text`` appears in the log (after its first ``since`` characters)."""
        deadline = time.monotonic() + timeout
        while text not in self.log(name)[since:]:
            if self.procs[name].poll() is not None:
                raise AssertionError(f"{name} exited with {self.procs[name].returncode}:\n{self.log(name)}")
            if time.monotonic() > deadline:
                raise AssertionError(f"{name} did not log {text!r} in {timeout} s:\n{self.log(name)}")
            time.sleep(0.1)

    def stop(self, name: str, sig: int = signal.SIGINT, timeout: float = 40.0) -> int:
        """Send ``sig`` and return the exit code."""
        proc = self.procs[name]
        proc.send_signal(sig)
        try:
            return proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGUSR1)  # the node prints every thread's stack: where it waits
            time.sleep(2.0)
            raise AssertionError(f"{name} still running {timeout} s after signal {sig}:\n{self.log(name)}") from None

    def close(self) -> None:
        for proc in self.procs.values():
            if proc.poll() is None:
                proc.kill()
                proc.wait(10)


class Probe:
    """A node in the test process: publishes clouds, prompts and tasks; records every output.

    ``namespaces`` prefix the output and task topics (e.g. "/llm/" for a namespaced node);
    ``reliable_clouds`` publishes clouds reliable (for a node with ``cloud_qos:=reliable``),
    else best effort like a depth camera.
    """

    OUTPUTS = {
        "grasps/result": (String, LATCHED),
        "grasps/joint_states": (JointState, LATCHED),
        "grasps/poses": (PoseArray, LATCHED),
        "grasps/markers": (MarkerArray, LATCHED),
        "grasps/gripper_poses": (PoseArray, LATCHED),
        "grasps/gripper_markers": (MarkerArray, LATCHED),
        "grasps/status": (DiagnosticArray, RELIABLE),
        "grasp_prompt": (String, RELIABLE),
        "task/answer": (String, LATCHED),
        "task/status": (DiagnosticArray, RELIABLE),
    }

    def __init__(self, domain_id: int, namespaces: tuple[str, ...] = ("/",), reliable_clouds: bool = False):
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id, signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node("t2g_test_probe", context=self.context)
        self.cond = threading.Condition()
        self.msgs: dict[str, list] = defaultdict(list)
        self.subs = {}
        self._param_clients: dict[str, AsyncParameterClient] = {}
        for ns in namespaces:
            for topic, (cls, qos) in self.OUTPUTS.items():
                full = ns + topic
                raw = cls is MarkerArray  # hundreds of thousands of points: deserialise on demand
                self.subs[full] = self.node.create_subscription(
                    cls, full, lambda msg, t=full: self._record(t, msg), qos, raw=raw)
        self.pubs = {
            "object_cloud": self.node.create_publisher(
                PointCloud2, "/object_cloud", QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
                if reliable_clouds else qos_profile_sensor_data),
            "grasp_prompt": self.node.create_publisher(String, "/grasp_prompt", RELIABLE),
        }
        for ns in namespaces:
            self.pubs[ns + "task"] = self.node.create_publisher(String, ns + "task", RELIABLE)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._spin = threading.Thread(target=self.executor.spin, daemon=True)
        self._spin.start()

    def _record(self, topic: str, msg: Any) -> None:
        with self.cond:
            self.msgs[topic].append(msg)
            self.cond.notify_all()

    def count(self, topic: str) -> int:
        with self.cond:
            return len(self.msgs[topic])

    def wait(self, topic: str, n: int, timeout: float = 30.0) -> list:
        """The first ``n`` messages on ``topic`` (full name)."""
        with self.cond:
            if not self.cond.wait_for(lambda: len(self.msgs[topic]) >= n, timeout):
                raise AssertionError(f"{topic}: {len(self.msgs[topic])} messages after {timeout} s, expected {n}")
            return list(self.msgs[topic][:n])

    def wait_stamped(self, topic: str, after: int, stamp: tuple[int, int], timeout: float = 30.0):
        """The first message on ``topic`` past its first ``after`` whose header stamp is ``stamp``
        (sec, nanosec): a request's output, not a late one of the request before it."""
        with self.cond:
            found = []

            def ready() -> bool:
                found[:] = [m for m in self.msgs[topic][after:] if header_stamp(m) == stamp][:1]
                return bool(found)

            if not self.cond.wait_for(ready, timeout):
                seen = [header_stamp(m) for m in self.msgs[topic][after:]]
                raise AssertionError(f"{topic}: no message stamped {stamp} after {timeout} s (stamps: {seen})")
            return found[0]

    def wait_matched(self, pubs: tuple[str, ...], subs: tuple[str, ...], nodes: tuple[str, ...],
                     timeout: float = 30.0) -> None:
        """Until the named publishers and subscriptions see their peers, and each of ``nodes`` has
        matched this probe's endpoints too (a parameter request answered: see :meth:`handshake`)."""
        deadline = time.monotonic() + timeout
        while not (all(self.pubs[p].get_subscription_count() for p in pubs)
                   and all(self.subs[s].get_publisher_count() for s in subs)):
            if time.monotonic() > deadline:
                raise AssertionError(f"publishers {pubs} / subscriptions {subs} not matched in {timeout} s")
            time.sleep(0.05)
        for name in nodes:
            self.handshake(name, max(deadline - time.monotonic(), 1.0))

    def handshake(self, node_name: str, timeout: float = 30.0) -> None:
        """Until ``node_name`` answers a parameter request. Discovery announces a participant's endpoints
        in the order they were made, and the parameter client is made after every publisher and
        subscription of the probe: once the node answers, it has matched all of them."""
        client = self._param_client(node_name)
        deadline = time.monotonic() + timeout
        while not self._answered(client.get_parameters(["use_sim_time"]), 1.0):
            if time.monotonic() > deadline:
                raise AssertionError(f"{node_name} answered no parameter request in {timeout} s")

    @staticmethod
    def _answered(future, timeout: float) -> bool:
        done = threading.Event()
        future.add_done_callback(lambda _: done.set())
        return done.wait(timeout)

    def _param_client(self, node_name: str) -> AsyncParameterClient:
        if node_name not in self._param_clients:
            self._param_clients[node_name] = AsyncParameterClient(self.node, node_name)
        return self._param_clients[node_name]

    def send_cloud(self, cloud: PointCloud2, timeout: float = 30.0) -> None:
        """Publish reliable and wait until the node has it, so that a prompt sent next cannot overtake it."""
        pub = self.pubs["object_cloud"]
        assert pub.qos_profile.reliability == ReliabilityPolicy.RELIABLE, "make the probe with reliable_clouds"
        pub.publish(cloud)
        deadline = time.monotonic() + timeout
        # In short waits: rclpy holds the GIL while it waits, and the probe's executor needs it.
        while not pub.wait_for_all_acked(rclpy.duration.Duration(seconds=0.05)):
            assert time.monotonic() < deadline, f"cloud not acknowledged in {timeout} s"

    def ask(self, prompt: str, *, cloud: PointCloud2 | None = None, timeout: float = 60.0) -> dict:
        """Publish ``cloud`` (if any) then ``prompt``; the next grasps/result, parsed."""
        n = self.count("/grasps/result")
        if cloud is not None:
            self.send_cloud(cloud)
        self.pubs["grasp_prompt"].publish(String(data=prompt))
        return self.json_at("/grasps/result", n, timeout)

    def status_of(self, request_id: str, topic: str = "/grasps/status", timeout: float = 10.0):
        """The DiagnosticStatus that names ``request_id``."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.cond:
                for arr in self.msgs[topic]:
                    for st in arr.status:
                        if {kv.key: kv.value for kv in st.values}.get("request_id") == request_id:
                            return arr, st
                self.cond.wait(0.1)
        raise AssertionError(f"no status for {request_id} on {topic}")

    def result_of(self, request_id: str, topic: str = "/grasps/result", timeout: float = 60.0) -> dict:
        """The result JSON that names ``request_id``, parsed."""
        deadline = time.monotonic() + timeout
        with self.cond:
            while True:
                for msg in self.msgs[topic]:
                    res = json.loads(msg.data)
                    if res["request_id"] == request_id:
                        return res
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    raise AssertionError(f"no result for {request_id} on {topic} in {timeout} s")
                self.cond.wait(min(remaining, 0.5))

    def json_at(self, topic: str, index: int, timeout: float = 60.0) -> dict:
        """Message ``index`` (0-based) of a String JSON topic, parsed; waits for it."""
        return json.loads(self.wait(topic, index + 1, timeout)[index].data)

    def set_params(self, node_name: str, values: dict[str, Any], timeout: float = 10.0) -> list:
        """Set parameters through the node's parameter services; the SetParametersResult of each."""
        client = self._param_client(node_name)
        assert client.wait_for_services(timeout), f"no parameter services of {node_name}"
        future = client.set_parameters([Parameter(k, value=v) for k, v in values.items()])
        if not self._answered(future, timeout):
            raise AssertionError(f"set_parameters on {node_name} got no answer in {timeout} s")
        return list(future.result().results)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


@pytest.fixture
def graph(served):
    """The shared Graph, for a module whose ``served`` fixture yields a ``Served`` of (graph, probe)."""
    return served.get()[0]


@pytest.fixture
def probe(served):
    """The shared Probe of such a module."""
    return served.get()[1]


@pytest.fixture(scope="session")
def ros(restartable) -> types.SimpleNamespace:
    """The helpers of this file, for test modules (conftest is not importable under importlib mode)."""
    return types.SimpleNamespace(Graph=Graph, Probe=Probe, Served=restartable, FAST=FAST, module_cmd=module_cmd,
                                 param_args=param_args)


@pytest.fixture(scope="session")
def object_points() -> dict[str, np.ndarray]:
    """Surface samples (2,048 points, metres) of procedural objects, by category."""
    from t2g_core.data.objects import generate_object
    from t2g_core.geometry.sampling import sample_surface

    return {c: sample_surface(generate_object(c, 0), 2048, seed=0).points for c in ("mug", "knife")}
