"""Launch the grasp node and the task node (for users with a full ROS 2 install).

    ros2 launch text2grasp_ros text2grasp.launch.py namespace:=t2g params_file:=my.yaml use_params_file:=true

Without launch_ros (pip-only installs) use ``t2g-launch``, which runs both
nodes in one process.
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition, UnlessCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

PACKAGE = "text2grasp_ros"
# (console script that ament_python installs in lib/text2grasp_ros, node name)
NODES = (("t2g-grasp-node", "t2g_grasp_node"), ("t2g-task-node", "t2g_task_node"))


def generate_launch_description() -> LaunchDescription:
    """Both nodes in one namespace, with the parameter file when use_params_file is true."""
    ns = LaunchConfiguration("namespace")
    params = LaunchConfiguration("params_file")
    has_params = LaunchConfiguration("use_params_file")
    nodes = []
    for exe, name in NODES:
        nodes.append(Node(package=PACKAGE, executable=exe, name=name, namespace=ns,
                          parameters=[params], condition=IfCondition(has_params), output="screen"))
        nodes.append(Node(package=PACKAGE, executable=exe, name=name, namespace=ns,
                          condition=UnlessCondition(has_params), output="screen"))
    return LaunchDescription([
        DeclareLaunchArgument("namespace", default_value=""),
        DeclareLaunchArgument("params_file", default_value=""),
        DeclareLaunchArgument("use_params_file", default_value="false"),
        *nodes,
    ])
