"""The ROS demo seeds its grasp node, so `make demo` repeats; a seed the user passes wins."""
from t2g_ros.demo import node_arguments


def test_the_demo_seeds_the_node_unless_told_otherwise():
    assert node_arguments("", 0) == ["--ros-args", "-p", "seed:=0"]
    assert node_arguments("--ros-args -p num_grasps:=8", 3) == ["--ros-args", "-p", "num_grasps:=8", "-p", "seed:=3"]
    assert node_arguments("--ros-args -p seed:=7", 0) == ["--ros-args", "-p", "seed:=7"]
