"""Conversions between ROS 2 messages and plain Python / numpy data.

One module per kind: ``point_cloud2`` (PointCloud2 <-> numpy, the API of
``sensor_msgs_py.point_cloud2``), ``cdr`` (raw CDR bytes <-> rclpy messages),
``grasp_msgs`` (GraspSet -> JointState, PoseArray, DiagnosticArray, result
JSON), ``grasp_markers`` (GraspSet -> MarkerArray of hand meshes),
``grasp_request`` (one grasp request: cloud + prompt -> result, outputs, status),
``joint_names`` (the JointState naming convention).
Imports rclpy message packages, never ``t2g_ros``.
"""
