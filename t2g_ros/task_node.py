"""``t2g-task-node``: a task sentence ("I want to cut an apple") -> a part prompt for the grasp node.

Topics (relative): in ``task`` (std_msgs/String); out ``grasp_prompt``
(String, the template prompt, e.g. "Grasp the handle of the knife"),
``task/answer`` (String JSON: ``request_id``, ``task``, ``ok``, ``error`` and
the TaskAnswer's ``category``, ``part``, ``prompt``, ``reason``, ``source``,
``unknown_object``)
and ``task/status`` (DiagnosticArray).

Parsing runs on a worker thread, so a slow or dead endpoint never blocks
the executor; with ``backend:=openai`` one task takes at most
``timeout_s * (1 + retries)`` seconds. An endpoint that fails or answers
nonsense degrades to the offline parser: the answer's source says
"offline (fallback: WHY)", and the node logs a warning and publishes a WARN
status. An ambiguous or unknown task publishes no prompt: only the answer,
whose reason asks for what is missing, and a WARN status; a task about an
object the project does not have ("grasp the banana") names it in
``unknown_object`` and grasps nothing else instead. A bad task (empty,
binary, too long) gets an ``ok: false`` answer and an ERROR status.
"""
from __future__ import annotations

import json
import threading
import time
import traceback
from dataclasses import dataclass
from typing import Any
from urllib.parse import urlparse

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from std_msgs.msg import Header, String

from msg_adapters.grasp_msgs import MAX_ECHOED_PROMPT, diagnostic_array
from t2g_core.domain.taxonomy import CATEGORY_BY_KEY
from t2g_core.errors import InputError
from t2g_core.tasks import BACKENDS, TaskAnswer, TaskParser, make_task_parser
from t2g_core.tasks.answer import ANSWER_FIELDS
from t2g_ros import params, qos
from t2g_ros.node_runner import node_main
from t2g_ros.params import ParamSpec
from t2g_ros.request_queue import LatestWinsQueue
from t2g_ros.severity_log import log_at

NODE_NAME = "t2g_task_node"
FALLBACK_SOURCE = "offline (fallback"  # how OpenAITaskParser marks an offline answer
TASK_QUEUE_SIZE = 4


def _check_url(value: Any) -> str | None:
    if not value:
        return None
    parsed = urlparse(value)
    if parsed.scheme in ("http", "https") and parsed.netloc:
        return None
    return f"base_url must be an http(s) URL such as http://localhost:11434/v1, got {value!r}"


def _check_category(value: Any) -> str | None:
    if not value or value in CATEGORY_BY_KEY:
        return None
    return f"category must be empty or one of {', '.join(CATEGORY_BY_KEY)}, got {value!r}"


PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("backend", "offline", "task parser: offline rules, or an OpenAI-compatible chat model "
              "(falls back to offline when it fails)", choices=BACKENDS),
    ParamSpec("base_url", "", "OpenAI-compatible endpoint, e.g. http://localhost:11434/v1 "
              "(empty: $OPENAI_BASE_URL, else OpenAI's)", check=_check_url),
    ParamSpec("model", "", "chat model name (empty: $OPENAI_MODEL, else gpt-4o-mini)"),
    ParamSpec("api_key_env", "OPENAI_API_KEY", "environment variable that holds the API key (unset: none sent)"),
    ParamSpec("timeout_s", 10.0, "seconds one attempt may take", bounds=(0.1, 120.0)),
    ParamSpec("retries", 1, "attempts after a failed one", bounds=(0, 5)),
    ParamSpec("category", "", "the object in view, as a category key (empty: unknown)", check=_check_category),
)
PARSER_PARAMS = ("backend", "base_url", "model", "api_key_env", "timeout_s", "retries")


@dataclass(frozen=True)
class TaskRequest:
    request_id: str
    task: str
    received: float  # time.monotonic() s


class TaskNode(Node):
    """The task node: one worker thread parses tasks, newest first when they pile up."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        params.declare(self, PARAMS)
        self._count = 0
        self._parser: TaskParser | None = None
        self._parser_key: tuple | None = None
        self.requests: LatestWinsQueue[TaskRequest] = LatestWinsQueue(TASK_QUEUE_SIZE)
        self.pub_prompt = self.create_publisher(String, "grasp_prompt", qos.RELIABLE)
        self.pub_answer = self.create_publisher(String, "task/answer", qos.LATCHED)
        self.pub_status = self.create_publisher(DiagnosticArray, "task/status", qos.RELIABLE)
        self.create_subscription(String, "task", self._on_task, qos.RELIABLE)
        self._worker = threading.Thread(target=self._work, name="t2g-task-worker", daemon=True)
        self._worker.start()
        self.get_logger().info(f"ready: waiting for tasks on task (back end {self.get_parameter('backend').value})")

    def _on_task(self, msg: String) -> None:
        self._count += 1
        req = TaskRequest(f"{self.get_name()}-{self._count}", msg.data, time.monotonic())
        for old in self.requests.put(req):
            self._answer(old, None, "superseded by a newer task", "WARN")

    def _work(self) -> None:
        while (req := self.requests.get()) is not None:
            try:
                self._serve(req)
            except Exception:  # a bug must not stop the worker
                if not self.context.ok():
                    return
                self.get_logger().error(f"{req.request_id}: internal error\n{traceback.format_exc()}")
                self._answer(req, None, "internal error in the task node; see its log", "ERROR")

    def _current_parser(self, p: dict[str, Any]) -> TaskParser:
        """The parser for the current settings, rebuilt when they change (worker thread only)."""
        key = tuple(p[name] for name in PARSER_PARAMS)
        if key != self._parser_key:
            self._parser = make_task_parser(
                p["backend"], base_url=p["base_url"] or None, model=p["model"] or None,
                timeout=p["timeout_s"], retries=p["retries"], api_key_env=p["api_key_env"],
            )
            self._parser_key = key
        return self._parser

    def _serve(self, req: TaskRequest) -> None:
        p = params.values(self, PARAMS)
        try:
            answer = self._current_parser(p).parse(req.task, p["category"] or None)
        except InputError as exc:
            self._answer(req, None, str(exc), "ERROR")
            return
        if answer.prompt is not None:
            self.pub_prompt.publish(String(data=answer.prompt))
        notes = []
        if answer.source.startswith(FALLBACK_SOURCE):
            notes.append(f"the {p['backend']} back end failed, answered offline: {answer.source}")
        if answer.prompt is None:
            notes.append(f"no prompt: {answer.reason}")
        level, message = ("WARN", "; ".join(notes)) if notes else ("OK", answer.prompt)
        self._answer(req, answer, message, level)

    def _answer(self, req: TaskRequest, answer: TaskAnswer | None, message: str, level: str) -> None:
        """Publish the answer JSON and the status of a task, and log them."""
        fields = answer.to_dict() if answer else dict.fromkeys(ANSWER_FIELDS)
        if answer is None:
            fields["reason"] = message
        ok = answer is not None
        payload = {"request_id": req.request_id, "task": req.task[:MAX_ECHOED_PROMPT], "ok": ok,
                   "error": None if ok else message, **fields}
        self.pub_answer.publish(String(data=json.dumps(payload, ensure_ascii=False)))
        header = Header(stamp=self.get_clock().now().to_msg())
        self.pub_status.publish(diagnostic_array(header, level, message, {
            "request_id": req.request_id, "latency_s": time.monotonic() - req.received,
            "source": fields["source"], "category": fields["category"], "part": fields["part"],
            "prompt": fields["prompt"], "unknown_object": fields["unknown_object"], "error": None if ok else message,
        }, name=self.get_name()))
        log_at(self.get_logger(), level, f"{req.request_id}: {message}")

    def destroy_node(self) -> None:
        """Stop the worker (it finishes the task in hand), then destroy the node."""
        self.requests.close()
        if self._worker.is_alive():
            self._worker.join(timeout=30.0)
        super().destroy_node()


main = node_main("t2g-task-node", "Text2Grasp task node: task sentences to part prompts.",
                 TaskNode, NODE_NAME, PARAMS)


if __name__ == "__main__":
    raise SystemExit(main())
