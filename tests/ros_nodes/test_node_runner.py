"""``run_nodes``: how a spin that ends by shutdown, by a signal mid-wait or by a real error exits (in-process rclpy)."""
from __future__ import annotations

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
