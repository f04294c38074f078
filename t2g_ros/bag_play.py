"""Play a rosbag2 bag into live topics: the recorded raw CDR bytes, with the
recorded timing (scaled by a rate) and each topic's recorded QoS.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosbags.rosbag2 import Reader
from rosbags.rosbag2.errors import ReaderError
from rosgraph_msgs.msg import Clock
from tqdm import tqdm

from msg_adapters.cdr import message_class
from t2g_core.errors import InputError
from t2g_ros.bag_qos import offer_for_recorded
from t2g_ros.bag_session import ros_node

__all__ = ["PlaySummary", "play"]

# Longest single sleep, so Ctrl-C and /clock stay responsive (seconds).
_TICK_S = 0.05
# How long reliable publishers may take to have their last messages acknowledged.
_ACK_TIMEOUT_S = 2.0


@dataclass
class PlaySummary:
    """What a playback published: per topic its type and message count."""

    bag: str
    topics: dict[str, dict] = field(default_factory=dict)
    messages: int = 0
    loops: int = 0
    duration_s: float = 0.0
    stopped_by: str = ""


def play(
    bag: str | Path,
    *,
    rate: float = 1.0,
    loop: bool = False,
    clock_hz: float | None = None,
    topics: Sequence[str] | None = None,
    start_delay: float = 0.0,
    wait_for_subscribers: float = 0.0,
    ros_args: list[str] | None = None,
) -> PlaySummary:
    """Publish the messages of ``bag`` with their recorded timing until done or SIGINT/SIGTERM.

    :param rate: playback speed factor (2 = twice as fast).
    :param loop: start again at the end, until interrupted.
    :param clock_hz: if given, also publish the bag time on ``/clock``
        (rosgraph_msgs/Clock) at this rate, for nodes with ``use_sim_time``.
    :param topics: play only these topics (default all).
    :param start_delay: seconds to wait after creating the publishers, so
        subscribers discover them before the first message.
    :param wait_for_subscribers: first wait up to this many seconds until
        every played topic has a subscriber (DDS discovery can take seconds).
    :raises InputError: unreadable bag, unknown topics, bad rate or delays.
    """
    bag = Path(bag)
    if not rate > 0:
        raise InputError(f"--rate must be positive, got {rate}")
    if start_delay < 0 or wait_for_subscribers < 0:
        raise InputError(
            f"--start-delay and --wait-for-subscribers must be at least 0 s, got {start_delay}, {wait_for_subscribers}"
        )
    if clock_hz is not None and not clock_hz > 0:
        raise InputError(f"--clock rate must be positive Hz, got {clock_hz}")
    reader = _open(bag)
    try:
        by_topic = _select(reader, topics)
        with ros_node("t2g_bag_player", ros_args) as (node, _executor, stop):
            player = _Player(node, stop, reader, by_topic, rate, clock_hz, PlaySummary(bag=str(bag)))
            unheard = player.wait_for_subscribers(wait_for_subscribers)
            if wait_for_subscribers and unheard:
                node.get_logger().warning(f"no subscriber on {', '.join(unheard)}; playing anyway")
            start = time.monotonic()
            if player.sleep_until(start + start_delay):
                total = None if loop else sum(c.msgcount for c in player.connections)
                with tqdm(desc="playing", unit="msg", total=total, disable=None) as bar:
                    while player.play_once(bar) and loop and not stop.is_set():
                        pass  # each pass restarts the recorded timing
            player.wait_for_acks()
            summary = player.summary
            summary.stopped_by = "signal" if stop.is_set() else "end"
            summary.duration_s = round(time.monotonic() - start, 3)
            return summary
    finally:
        reader.close()


def _open(bag: Path) -> Reader:
    try:
        reader = Reader(bag)
        reader.open()
    except (ReaderError, OSError) as exc:
        died = bag.is_dir() and not (bag / "metadata.yaml").exists()
        hint = f"; if its recorder died, run: t2g bag reindex {bag}" if died else ""
        raise InputError(f"cannot read the bag {bag}: {exc}{hint}") from None
    return reader


def _select(reader: Reader, topics: Sequence[str] | None) -> dict[str, list]:
    """The bag's connections per topic, only ``topics`` if given (relative names mean root)."""
    by_topic: dict[str, list] = {}
    for conn in reader.connections:
        by_topic.setdefault(conn.topic, []).append(conn)
    if not topics:
        return by_topic
    wanted = [t if t.startswith("/") else f"/{t}" for t in topics]
    unknown = [t for t in wanted if t not in by_topic]
    if unknown:
        raise InputError(f"the bag has no topic {unknown}; its topics are {sorted(by_topic)}")
    return {t: by_topic[t] for t in wanted}


class _Player:
    """Publishers for a bag's topics (recorded QoS) and the timed passes over its messages."""

    def __init__(self, node: Node, stop: threading.Event, reader: Reader, by_topic: dict,
                 rate: float, clock_hz: float | None, summary: PlaySummary):
        self.stop, self.reader, self.rate, self.summary = stop, reader, rate, summary
        log = node.get_logger()
        self.publishers = {}
        for topic, conns in by_topic.items():
            try:
                cls = message_class(conns[0].msgtype)
            except InputError as exc:
                log.error(f"not playing {topic}: {exc}")
                continue
            qos = offer_for_recorded([q for c in conns for q in c.ext.offered_qos_profiles])
            self.publishers[topic] = node.create_publisher(cls, topic, qos)
            summary.topics[topic] = {"type": conns[0].msgtype, "messages": 0}
            log.info(f"playing {topic} [{conns[0].msgtype}] "
                     f"{qos.reliability.name.lower()} {qos.durability.name.lower()}")
        self.connections = [c for t in self.publishers for c in by_topic[t]]
        self.clock = _clock_publisher(node, clock_hz)

    def wait_for_subscribers(self, timeout: float) -> list[str]:
        """Wait up to ``timeout`` s until every topic has a subscriber; return the topics without."""
        deadline = time.monotonic() + timeout
        while True:
            unheard = [t for t, pub in self.publishers.items() if pub.get_subscription_count() == 0]
            if not unheard or self.stop.is_set() or time.monotonic() >= deadline:
                return unheard
            time.sleep(_TICK_S)

    def sleep_until(self, deadline: float, tick: Callable[[], None] = lambda: None) -> bool:
        """Sleep until ``deadline`` (monotonic s), calling ``tick`` meanwhile; False if stopped."""
        while not self.stop.is_set():
            tick()
            left = deadline - time.monotonic()
            if left <= 0:
                return True
            time.sleep(min(left, _TICK_S))
        return False

    def play_once(self, bar: tqdm) -> int:
        """One timed pass over the bag; returns the number of messages published."""
        if not self.connections:  # an empty filter would mean "all topics" to rosbags
            return 0
        sent, t0, wall0 = 0, None, 0.0
        for conn, stamp, raw in self.reader.messages(connections=self.connections):
            if t0 is None:
                t0, wall0 = stamp, time.monotonic()
            due = wall0 + (stamp - t0) / 1e9 / self.rate
            if not self.sleep_until(due, lambda: self.clock(t0 + int((time.monotonic() - wall0) * self.rate * 1e9))):
                break
            self.publishers[conn.topic].publish(bytes(raw))
            self.summary.topics[conn.topic]["messages"] += 1
            sent += 1
            bar.update(1)
        self.summary.messages += sent
        self.summary.loops += sent > 0
        return sent

    def wait_for_acks(self) -> None:
        """Give reliable subscribers time to acknowledge the last messages before the node goes."""
        deadline = time.monotonic() + _ACK_TIMEOUT_S
        for pub in self.publishers.values():
            if pub.qos_profile.reliability == ReliabilityPolicy.RELIABLE:
                left = max(0.0, deadline - time.monotonic())
                pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9)))


def _clock_publisher(node: Node, hz: float | None) -> Callable[[int], None]:
    """A function publishing a bag time (ns) on /clock at most ``hz`` times a second (no-op if None)."""
    if hz is None:
        return lambda _ns: None
    # Reliable depth 1 matches both reliable and best-effort /clock subscribers.
    pub = node.create_publisher(Clock, "/clock", QoSProfile(depth=1))
    period, last = 1.0 / hz, [float("-inf")]

    def publish(ns: int) -> None:
        now = time.monotonic()
        if now - last[0] >= period:
            last[0] = now
            msg = Clock()
            msg.clock.sec, msg.clock.nanosec = divmod(ns, 10**9)
            pub.publish(msg)

    return publish
