"""t2g-task-node processes (offline, and openai with a fake endpoint that maps every task to the knife)
answer a task about an object outside the taxonomy with "unknown object" and publish no prompt."""
from __future__ import annotations

import json
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest
from diagnostic_msgs.msg import DiagnosticStatus
from std_msgs.msg import String

pytestmark = pytest.mark.ros
CUT = "I want to cut an apple"
KNIFE_HANDLE = "Grasp the handle of the knife"


class KnifeChat(BaseHTTPRequestHandler):
    """POST /v1/chat/completions: always the knife's handle, whatever the task (a model that substitutes)."""

    def do_POST(self):  # noqa: N802 (http.server's name)
        self.rfile.read(int(self.headers.get("Content-Length", 0)))
        answer = {"category": "knife", "part": "handle", "reason": "peel it with a knife"}
        body = json.dumps({"choices": [{"message": {"role": "assistant", "content": json.dumps(answer)}}]}).encode()
        self.send_response(200)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    def log_message(self, *args):
        pass


@pytest.fixture(scope="module")
def chat_server():
    server = ThreadingHTTPServer(("127.0.0.1", 0), KnifeChat)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/v1"
    finally:
        server.shutdown()
        server.server_close()


@pytest.fixture(scope="module")
def probe(ros, tmp_path_factory, chat_server):
    graph = ros.Graph(tmp_path_factory.mktemp("task_unknown"))
    p = None
    try:
        graph.start("offline", ros.module_cmd("t2g_ros.task_node"))
        graph.start("llm", ros.module_cmd("t2g_ros.task_node", "-r", "__ns:=/llm", *ros.param_args({
            "backend": "openai", "base_url": chat_server, "model": "knife-model", "timeout_s": 10.0,
            "retries": 0})))
        for name in ("offline", "llm"):
            graph.wait_for_log(name, "ready")
        p = ros.Probe(graph.domain_id, namespaces=("/", "/llm/"))
        p.wait_matched(("/task", "/llm/task"),
                       ("/grasp_prompt", "/task/answer", "/task/status",
                        "/llm/grasp_prompt", "/llm/task/answer", "/llm/task/status"),
                       ("/t2g_task_node", "/llm/t2g_task_node"))
        yield p
    finally:
        if p is not None:
            p.close()
        graph.close()


def _ask(probe, task: str, ns: str) -> dict:
    n = probe.count(f"{ns}task/answer")
    probe.pubs[f"{ns}task"].publish(String(data=task))
    return probe.json_at(f"{ns}task/answer", n, timeout=30)


@pytest.mark.parametrize("ns, source", [("/", "offline"), ("/llm/", "offline (fallback: openai answered the 'knife'")])
@pytest.mark.parametrize("task", ["grasp the banana", "I want to peel a banana"])
def test_an_unknown_object_gets_an_unknown_object_answer_and_no_prompt(probe, ns, source, task):
    prompts = probe.count(f"{ns}grasp_prompt")
    answer = _ask(probe, task, ns)
    assert answer["ok"] is True and answer["task"] == task
    assert (answer["category"], answer["part"], answer["prompt"]) == (None, None, None)
    assert answer["unknown_object"] == "banana" and answer["source"].startswith(source)
    assert answer["reason"].startswith("Unknown object 'banana'")
    _, status = probe.status_of(answer["request_id"], f"{ns}task/status")
    assert status.level == DiagnosticStatus.WARN and "Unknown object 'banana'" in status.message
    assert {kv.key: kv.value for kv in status.values}["unknown_object"] == "banana"
    # Answers and prompts come in order: the next prompt on the topic is the next task's, not the banana's.
    assert _ask(probe, CUT, ns)["prompt"] == KNIFE_HANDLE
    assert probe.wait(f"{ns}grasp_prompt", prompts + 1)[prompts].data == KNIFE_HANDLE
