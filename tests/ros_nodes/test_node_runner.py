"""``run_nodes``: how a spin that ends by shutdown, by a signal mid-wait or by a real error exits (in-process rclpy)."""
from __future__ import annotations

import signal
import time

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node

from t2g_ros import node_runner


def _spin_raising(shutdown_first: bool):
    def spin(self):
        if shutdown_first:  # what a SIGINT does while the executor builds its wait set
            rclpy.shutdown(context=self.context)
        raise _rclpy.RCLError("failed to initialize wait set: the given context is not valid")
    return spin


@pytest.fixture
def made():
    nodes: list[Node] = []

    def make() -> Node:
        nodes.append(Node("t2g_runner_probe"))
        return nodes[-1]

    yield nodes, make
    rclpy.try_shutdown()


def test_an_rcl_error_on_a_shut_down_context_is_a_clean_stop(monkeypatch, made):
    nodes, make = made
    monkeypatch.setattr(SingleThreadedExecutor, "spin", _spin_raising(shutdown_first=True))
    assert node_runner.run_nodes([make], ["t2g_runner_probe"]) == 0
    assert len(nodes) == 1 and not rclpy.ok()


def test_an_rcl_error_on_a_live_context_propagates(monkeypatch, made):
    _, make = made
    monkeypatch.setattr(SingleThreadedExecutor, "spin", _spin_raising(shutdown_first=False))
    with pytest.raises(_rclpy.RCLError):
        node_runner.run_nodes([make], ["t2g_runner_probe"])
    assert not rclpy.ok()  # shut down on the way out all the same


def test_sigusr1_prints_every_threads_stack_and_the_node_goes_on(ros, tmp_path):
    g = ros.Graph(tmp_path)
    try:
        g.start("task", ros.module_cmd("t2g_ros.task_node", "-p", "backend:=offline"))
        g.wait_for_log("task", "ready")
        since = g.mark("task")
        g.procs["task"].send_signal(signal.SIGUSR1)
        g.wait_for_log("task", "most recent call first", timeout=20.0, since=since)
        time.sleep(1.0)  # the whole dump
        dump = g.log("task")[since:]
        assert "in _work" in dump and "in spin" in dump  # the worker thread and the spinning main thread
        assert g.procs["task"].poll() is None  # still serving
        assert g.stop("task", signal.SIGINT) == 0
    finally:
        g.close()
