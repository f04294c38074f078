"""Test helper run as its own process: a depth camera's stream of PointCloud2 on ``object_cloud``.

Once a subscriber is matched it publishes one cloud every 1/RATE s (sensor-data
QoS, best effort, as cameras do) as raw CDR, until COUNT clouds or SIGINT /
SIGTERM. After each publish it appends one line ``index length sha256`` of the
published bytes to OUT_LINES and flushes it, so a test can tell at any moment
how many clouds were sent and check what a recorder kept.

usage: python stream_publisher.py OUT_LINES RATE_HZ COUNT
"""
import hashlib
import signal
import sys
import threading
import time

import numpy as np
import rclpy
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header

from msg_adapters.cdr import to_cdr
from msg_adapters.point_cloud2 import create_cloud_xyz32

POINTS = 1000


def main(out: str, rate_hz: float, count: int) -> None:
    stop = threading.Event()
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, lambda *_: stop.set())
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = Node("t2g_test_stream_publisher")
    try:
        clouds = node.create_publisher(PointCloud2, "object_cloud", qos_profile_sensor_data)
        deadline = time.monotonic() + 30.0
        while clouds.get_subscription_count() == 0 and not stop.is_set():
            if time.monotonic() > deadline:
                raise SystemExit("no subscriber matched within 30 s")
            time.sleep(0.02)
        stop.wait(0.5)  # the subscriber side finishes matching too
        rng = np.random.default_rng(3)
        start = time.monotonic()
        with open(out, "w") as lines:
            for i in range(count):
                # On a schedule, so a slow publish does not stretch the stream.
                if stop.wait(max(0.0, start + i / rate_hz - time.monotonic())):
                    break
                cloud = create_cloud_xyz32(Header(frame_id=f"cam_{i}"), rng.normal(size=(POINTS, 3)))
                raw = to_cdr(cloud)
                clouds.publish(raw)
                lines.write(f"{i} {len(raw)} {hashlib.sha256(raw).hexdigest()}\n")
                lines.flush()
    finally:
        node.destroy_node()
        rclpy.shutdown()


if __name__ == "__main__":
    main(sys.argv[1], float(sys.argv[2]), int(sys.argv[3]))
