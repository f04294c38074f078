"""``main`` of every t2g node executable: ``--help``, rclpy set-up, spin, clean shutdown.

Nodes spin in one SingleThreadedExecutor: every callback is quick (the
heavy work runs in worker threads and the inference process), and rclpy's
MultiThreadedExecutor made the grasp node's timer late under fast clouds
while spending CPU on handing callbacks to its pool (NOTES.md has the
figures of ``scripts/bench_ros_load.py``). SIGINT and SIGTERM end the spin
(rclpy's signal handlers shut the context down; a signal that lands while the
executor builds its wait set surfaces as an RCLError on the dead context and
counts as the same clean stop); every node is then
destroyed (each stops and joins its worker threads in ``destroy_node``) and
rclpy shut down, and the exit code is 0. A refused parameter or a model that
cannot load ends the process with a one-line error and exit code 2.

For a node that seems stuck, ``kill -USR1 PID`` prints the stack of every
thread to stderr (``faulthandler``) and the node goes on; a stop that takes
longer than ``STOP_STACK_DUMP_S`` prints them by itself, and so does a crash
(a segmentation fault in the middleware).
"""
from __future__ import annotations

import argparse
import faulthandler
import os
import signal
import sys
from typing import Callable, Sequence

import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.utilities import remove_ros_args

from t2g_core.errors import InputError
from t2g_ros import params
from t2g_ros.params import ParamSpec

EXIT_BAD_SETUP = 2
STOP_STACK_DUMP_S = 20.0  # a clean stop takes well under a second; one this slow says where it waits


def parse_cli(prog: str, description: str, epilog: str, args: Sequence[str] | None) -> list[str]:
    """All arguments for rclpy; the non-ROS ones are checked here (only ``--help`` exists)."""
    argv = list(sys.argv if args is None else args)
    parser = argparse.ArgumentParser(
        prog=prog, description=description, epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter,
        usage=f"{prog} [--ros-args -p NAME:=VALUE ... --params-file FILE -r FROM:=TO ...]",
    )
    parser.parse_args(remove_ros_args(argv)[1:])
    return argv


def run_nodes(factories: Sequence[Callable[[], Node]], argv: list[str]) -> int:
    """Create the nodes (in order) after ``rclpy.init(args=argv)`` and spin them until shutdown."""
    faulthandler.enable(all_threads=True)  # a crash in rcl prints every thread's stack to stderr
    faulthandler.register(signal.SIGUSR1, all_threads=True)
    rclpy.init(args=argv)
    nodes: list[Node] = []
    executor = SingleThreadedExecutor()
    code = 0
    try:
        for make in factories:
            nodes.append(make())
        for node in nodes:
            executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except _rclpy.RCLError:
        if executor.context.ok():
            raise
    except (InputError, ParameterException) as exc:
        print(f"{os.path.basename(argv[0])}: error: {exc}", file=sys.stderr)
        code = EXIT_BAD_SETUP
    finally:
        faulthandler.dump_traceback_later(STOP_STACK_DUMP_S)
        try:
            executor.shutdown()
            for node in reversed(nodes):
                node.destroy_node()
            rclpy.try_shutdown()
        finally:
            faulthandler.cancel_dump_traceback_later()
    return code


def node_main(prog: str, description: str, node: type[Node], node_name: str,
              specs: Sequence[ParamSpec]) -> Callable[[Sequence[str] | None], int]:
    """The ``main`` of a one-node executable; its ``--help`` lists the node's parameters."""

    def main(args: Sequence[str] | None = None) -> int:
        argv = parse_cli(prog, description, params.help_text(node_name, specs), args)
        return run_nodes([node], argv)

    return main
