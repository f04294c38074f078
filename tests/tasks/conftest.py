"""A fake OpenAI-compatible chat server on loopback, one behaviour per URL prefix.

``{base}/{mode}/v1`` behaves as ``mode`` (see ``_reply``); every request is
recorded (path, headers, JSON body) in ``server.requests``.
"""
from __future__ import annotations

import json
import socket
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

GOOD = {"category": "knife", "part": "blade", "reason": "the giver holds the blade"}
SLEEP_S = 1.5


def _reply(mode: str, body: dict, count: int) -> tuple[int, object]:
    """(status, chat content or raw error object) for one request in ``mode``."""
    answers = {
        "good": json.dumps(GOOD),
        "fenced": "Sure! Here it is:\n```json\n" + json.dumps(GOOD) + "\n```\nAnything else?",
        "prose": "I think the answer is " + json.dumps(GOOD) + " because knives are handed over blade first.",
        "display": json.dumps({"category": "Frying Pan", "part": "Handle", "reason": "cooking"}),
        "clarify": json.dumps({"category": None, "part": None, "reason": "Which object do you mean?"}),
        "unknown_object": json.dumps({"category": None, "part": None, "unknown_object": "Banana",
                                      "reason": "I have no banana"}),
        "peeling_knife": json.dumps({"category": "knife", "part": "handle", "reason": "peel it with a knife"}),
        "malformed": "{category: knife, part: blade",
        "invalid_part": json.dumps({"category": "knife", "part": "cap", "reason": "twist"}),
        "unknown_category": json.dumps({"category": "teapot", "part": "spout", "reason": "tea"}),
        "wrong_types": json.dumps({"category": 3, "part": ["blade"], "reason": 7}),
        "list": json.dumps([GOOD]),
        "paraphrases": json.dumps(
            {
                "paraphrases": [
                    "Grab the mug by its handle",
                    "Hold the cup by the handle please",
                    "Take the mug by its body",  # wrong part
                    "Grab the knife by its handle",  # another object
                    "Lift the mug at its handle and not the body",
                    42,
                    "Grab the mug by its handle",  # duplicate
                ]
            }
        ),
    }
    if mode in answers:
        return 200, answers[mode]
    if mode == "sleep":
        time.sleep(SLEEP_S)
        return 200, answers["good"]
    if mode == "error500":
        return 500, {"error": {"message": "internal error"}}
    if mode == "flaky":  # fails once, then answers
        return (500, {"error": {"message": "busy"}}) if count == 1 else (200, answers["good"])
    if mode == "unauthorized":
        return 401, {"error": {"message": "invalid api key"}}
    if mode == "no_json_mode":  # an older server that rejects response_format
        if "response_format" in body:
            return 400, {"error": {"message": "unknown field: response_format"}}
        return 200, answers["good"]
    if mode == "not_chat":
        return 200, None
    return 404, {"error": {"message": f"no mode {mode}"}}


class _Handler(BaseHTTPRequestHandler):
    def do_POST(self) -> None:  # noqa: N802 (http.server's name)
        length = int(self.headers.get("Content-Length", 0))
        body = json.loads(self.rfile.read(length) or b"{}")
        mode = self.path.strip("/").split("/")[0]
        with self.server.lock:
            self.server.requests.append({"path": self.path, "headers": dict(self.headers), "body": body})
            self.server.counts[mode] = self.server.counts.get(mode, 0) + 1
            count = self.server.counts[mode]
        status, payload = _reply(mode, body, count)
        if status == 200 and payload is not None:
            data = {"choices": [{"index": 0, "message": {"role": "assistant", "content": payload}}]}
        elif status == 200:
            data = {"object": "something else"}
        else:
            data = payload
        raw = json.dumps(data).encode()
        try:
            self.send_response(status)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(raw)))
            self.end_headers()
            self.wfile.write(raw)
        except (BrokenPipeError, ConnectionResetError):  # the client gave up (timeout tests)
            pass

    def log_message(self, *args) -> None:  # keep test output quiet
        pass


@pytest.fixture(scope="module")
def fake_server():
    server = ThreadingHTTPServer(("127.0.0.1", 0), _Handler)
    server.daemon_threads = True
    server.block_on_close = False
    server.requests = []
    server.counts = {}
    server.lock = threading.Lock()
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    server.base = f"http://127.0.0.1:{server.server_address[1]}"
    yield server
    server.shutdown()
    server.server_close()


@pytest.fixture
def closed_port_url() -> str:
    """A loopback URL where nothing listens (connection refused)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    return f"http://127.0.0.1:{port}/v1"
