"""``t2g-launch``: the grasp node and the task node in one process, one executor.

For installs without ``ros2 launch`` (pip only). ROS arguments apply to both
nodes: ``-r __ns:=/robot`` puts both in a namespace; a params file with one
section per node name sets each node's own parameters::

    t2g_grasp_node:
      ros__parameters: {num_grasps: 10}
    t2g_task_node:
      ros__parameters: {backend: openai, base_url: "http://localhost:11434/v1"}

``-p NAME:=VALUE`` sets NAME on every node that has it. SIGINT or SIGTERM
stops both cleanly (exit code 0).
"""
from __future__ import annotations

from typing import Sequence

from t2g_ros import grasp_node, params, task_node
from t2g_ros.node_runner import parse_cli, run_nodes


def main(args: Sequence[str] | None = None) -> int:
    epilog = "\n\n".join([
        params.help_text(params.GRASP_NODE_NAME, params.GRASP_PARAMS),
        params.help_text(task_node.NODE_NAME, task_node.PARAMS),
    ])
    argv = parse_cli("t2g-launch", "Text2Grasp: the grasp node and the task node in one process.", epilog, args)
    return run_nodes([task_node.TaskNode, grasp_node.GraspNode], argv)


if __name__ == "__main__":
    raise SystemExit(main())
