"""The QoS profiles of every t2g topic, in one table (nodes, ``t2g bag run`` and the demo client).

``LATCHED`` keeps the last message for late joiners (RViz, a robot that
subscribes after the fact); ``RELIABLE`` is a volatile stream that loses
nothing while subscribers keep up; ``CLOUD`` are the two choices of the grasp
node's ``cloud_qos`` parameter: best effort like a depth camera, or reliable
(depth 1: only the newest cloud matters).
"""
from __future__ import annotations

from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data

__all__ = ["CLOUD", "LATCHED", "RELIABLE", "SENSOR_DATA", "output_qos"]

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
SENSOR_DATA = qos_profile_sensor_data
CLOUD = {"sensor_data": SENSOR_DATA, "reliable": QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)}


def output_qos(latched: bool) -> QoSProfile:
    """The profile of an output topic: latched (the last result) or a reliable stream."""
    return LATCHED if latched else RELIABLE
