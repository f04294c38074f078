"""t2g-launch (both nodes, one process, per-node params file) and a t2g-task-node that asks a fake
OpenAI-compatible server on loopback, which answers, is slow, or is down."""
from __future__ import annotations

import json
import signal
import socket
import threading
import time
from contextlib import contextmanager
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest
from diagnostic_msgs.msg import DiagnosticStatus
from std_msgs.msg import Header, String

from msg_adapters.point_cloud2 import create_cloud_xyz32

pytestmark = pytest.mark.ros
CUT = "I want to cut an apple"
KNIFE_HANDLE = "Grasp the handle of the knife"
PARAMS_FILE = """\
t2g_grasp_node:
  ros__parameters: {num_grasps: 3, diffusion_steps: 4, opt_iterations: 3, seed: 0, max_cloud_age_s: 30.0}
t2g_task_node:
  ros__parameters: {backend: offline}
"""
LLM_TIMEOUT_S = 1.5


class FakeChat(BaseHTTPRequestHandler):
    """POST /v1/chat/completions: answers knife/handle, after ``delay_s`` seconds."""

    delay_s = 0.0
    received = threading.Event()  # set by each request

    def do_POST(self):  # noqa: N802 (http.server's name)
        type(self).received.set()
        self.rfile.read(int(self.headers.get("Content-Length", 0)))
        time.sleep(self.delay_s)
        answer = {"category": "knife", "part": "handle", "reason": "cutting needs the handle"}
        body = json.dumps({"choices": [{"message": {"role": "assistant", "content": json.dumps(answer)}}]}).encode()
        try:
            self.send_response(200)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)
        except OSError:
            pass  # the client gave up (timed out)

    def log_message(self, *args):
        pass


@pytest.fixture(scope="module")
def chat_server():
    server = ThreadingHTTPServer(("127.0.0.1", 0), FakeChat)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/v1"
    finally:
        server.shutdown()
        server.server_close()


def _dead_url() -> str:
    with socket.socket() as s:  # a port that was free a moment ago: nothing listens there
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    return f"http://127.0.0.1:{port}/v1"


def _start_launch(ros, g) -> None:
    """``t2g-launch`` (grasp node and task node in one process) with PARAMS_FILE, until both are ready."""
    params = g.tmp / "params.yaml"
    params.write_text(PARAMS_FILE)
    g.start("launch", ros.module_cmd("t2g_ros.launch_all", "--params-file", str(params)))
    g.wait_for_log("launch", "ready: waiting for tasks")
    g.wait_for_log("launch", "ready: waiting for clouds", timeout=180)


def _start_llm(ros, g, chat_server: str) -> None:
    """A task node in /llm on the OpenAI back end of the fake chat server, until it is ready."""
    g.start("llm", ros.module_cmd(
        "t2g_ros.task_node", "-r", "__ns:=/llm", *ros.param_args({
            "backend": "openai", "base_url": chat_server, "model": "fake-model",
            "timeout_s": LLM_TIMEOUT_S, "retries": 0})))
    g.wait_for_log("llm", "ready")


@contextmanager
def _task_graph(ros, tmp, chat_server):
    """The task node in /llm, t2g-launch, and a probe matched to all three nodes."""
    g = ros.Graph(tmp)
    try:
        _start_llm(ros, g, chat_server)
        _start_launch(ros, g)
        p = ros.Probe(g.domain_id, namespaces=("/", "/llm/"))
        try:
            p.wait_matched(("object_cloud", "/task", "/llm/task"),
                           ("/grasp_prompt", "/task/answer", "/task/status", "/grasps/result",
                            "/llm/grasp_prompt", "/llm/task/answer", "/llm/task/status"),
                           ("/t2g_task_node", "/t2g_grasp_node", "/llm/t2g_task_node"))
            yield g, p
        finally:
            p.close()
    finally:
        g.close()


@pytest.fixture(scope="module")
def served(ros, tmp_path_factory, chat_server):
    """One graph for the module; the signal tests stop it, and a test after them starts another."""
    graph = ros.Served(lambda: _task_graph(ros, tmp_path_factory.mktemp("task_node"), chat_server))
    yield graph
    graph.discard()


@contextmanager
def camera(probe, points, hz: float = 10.0):
    """Publish the cloud best effort at ``hz`` like a depth camera, while the block runs."""
    stop = threading.Event()
    cloud = create_cloud_xyz32(Header(frame_id="camera_depth_optical_frame"), points)

    def run():
        while not stop.is_set():
            probe.pubs["object_cloud"].publish(cloud)
            stop.wait(1.0 / hz)

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join(2.0)


def _ask(probe, task: str, ns: str = "/", timeout: float = 30.0) -> dict:
    n = probe.count(f"{ns}task/answer")
    probe.pubs[f"{ns}task"].publish(String(data=task))
    return probe.json_at(f"{ns}task/answer", n, timeout)


def test_a_task_becomes_a_prompt_and_grasps(probe, object_points):
    prompts, results = probe.count("/grasp_prompt"), probe.count("/grasps/result")
    with camera(probe, object_points["knife"]):
        answer = _ask(probe, CUT)
        assert answer["ok"] is True and answer["task"] == CUT
        assert (answer["category"], answer["part"], answer["prompt"]) == ("knife", "handle", KNIFE_HANDLE)
        assert answer["source"] == "offline" and answer["reason"]
        assert probe.wait("/grasp_prompt", prompts + 1)[prompts].data == KNIFE_HANDLE
        _, status = probe.status_of(answer["request_id"], "/task/status")
        assert status.level == DiagnosticStatus.OK and status.name == "t2g_task_node"
        res = probe.json_at("/grasps/result", results, timeout=60)
    assert res["ok"] is True, res["error"]
    assert res["prompt"] == KNIFE_HANDLE and res["frame_id"] == "camera_depth_optical_frame"
    assert (res["category"], res["part"]) == ("knife", "handle")
    assert len(res["grasps"]) == 3  # from the grasp node's section of the params file


def test_an_ambiguous_task_publishes_no_prompt(probe):
    prompts = probe.count("/grasp_prompt")
    answer = _ask(probe, "grasp it")
    assert answer["ok"] is True and answer["prompt"] is None and answer["reason"]
    _, status = probe.status_of(answer["request_id"], "/task/status")
    assert status.level == DiagnosticStatus.WARN and answer["reason"] in status.message
    # Tasks are answered in order and prompts arrive in order: the next task's prompt comes first.
    assert _ask(probe, CUT)["prompt"] == KNIFE_HANDLE
    assert probe.wait("/grasp_prompt", prompts + 1)[prompts].data == KNIFE_HANDLE


def test_a_bad_task_is_answered_with_an_error(probe):
    answer = _ask(probe, "   ")
    assert answer["ok"] is False and "empty" in answer["error"]
    _, status = probe.status_of(answer["request_id"], "/task/status")
    assert status.level == DiagnosticStatus.ERROR


def test_task_parameters_are_validated(probe):
    bad_category, bad_url, backend = [
        probe.set_params("/llm/t2g_task_node", {name: value})[0]
        for name, value in (("category", "spaceship"), ("base_url", "ftp://x"), ("backend", "oracle"))
    ]
    assert not bad_category.successful and "category must be empty or one of" in bad_category.reason
    assert not bad_url.successful and "http(s) URL" in bad_url.reason
    assert not backend.successful and "offline, openai" in backend.reason


def test_the_openai_back_end_answers(probe):
    FakeChat.delay_s = 0.0
    prompts = probe.count("/llm/grasp_prompt")
    answer = _ask(probe, CUT, ns="/llm/")
    assert answer["source"] == "openai:fake-model" and answer["prompt"] == KNIFE_HANDLE
    assert probe.wait("/llm/grasp_prompt", prompts + 1)[prompts].data == KNIFE_HANDLE
    _, status = probe.status_of(answer["request_id"], "/llm/task/status")
    assert status.level == DiagnosticStatus.OK


def test_a_slow_endpoint_degrades_to_offline_with_a_warning(graph, probe):
    FakeChat.delay_s = 3.0
    try:
        n = probe.count("/llm/task/answer")
        FakeChat.received.clear()
        probe.pubs["/llm/task"].publish(String(data=CUT))
        assert FakeChat.received.wait(10.0), "the endpoint got no request"
        # While the worker waits for the endpoint, the executor still answers at once.
        start = time.monotonic()
        assert probe.set_params("/llm/t2g_task_node", {"retries": 0})[0].successful
        assert time.monotonic() - start < LLM_TIMEOUT_S / 3
        answer = probe.json_at("/llm/task/answer", n, timeout=10)
    finally:
        FakeChat.delay_s = 0.0
    assert answer["source"].startswith("offline (fallback: openai timed out")
    assert answer["prompt"] == KNIFE_HANDLE  # the offline answer still gets a prompt out
    _, status = probe.status_of(answer["request_id"], "/llm/task/status")
    assert status.level == DiagnosticStatus.WARN and "answered offline" in status.message
    graph.wait_for_log("llm", f"{answer['request_id']}: the openai back end failed, answered offline", timeout=5)
    line = next(x for x in graph.log("llm").splitlines() if f"{answer['request_id']}: the openai" in x)
    assert line.startswith("[WARN]")


def test_a_dead_endpoint_degrades_to_offline_with_a_warning(probe, chat_server):
    assert probe.set_params("/llm/t2g_task_node", {"base_url": _dead_url()})[0].successful
    try:
        answer = _ask(probe, CUT, ns="/llm/")
    finally:
        probe.set_params("/llm/t2g_task_node", {"base_url": chat_server})
    assert answer["source"].startswith("offline (fallback: openai unreachable")
    _, status = probe.status_of(answer["request_id"], "/llm/task/status")
    assert status.level == DiagnosticStatus.WARN


def test_signals_stop_the_nodes_cleanly(served):
    g = served.get()[0]
    try:
        for name, sig in (("llm", signal.SIGINT), ("launch", signal.SIGTERM)):
            code = g.stop(name, sig)
            assert code == 0, f"{name} exited {code} after signal {sig}:\n{g.log(name)[-3000:]}"
            assert "Traceback" not in g.log(name)
    finally:
        served.discard()  # stopped: a later test starts the graph again
