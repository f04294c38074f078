"""Record live topics into a rosbag2 bag (mcap or sqlite3) that ``ros2 bag`` reads.

Messages are stored as the raw CDR bytes DDS delivered (no deserialisation),
stamped with the time the middleware received them (ns, system clock; the node's
clock where the middleware gives none). Each topic is subscribed
once it appears in the graph, with the type the graph reports and a QoS that
hears all its publishers; their offered QoS profiles are stored in the bag's
metadata, as ``ros2 bag record`` stores them.

What arrived is flushed to disk every :data:`FLUSH_PERIOD_S`, so a recorder
killed with SIGKILL loses at most the last second; ``t2g bag reindex`` then
rebuilds the bag's index and metadata.yaml. SIGINT / SIGTERM close the bag.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

from rclpy.node import Node
from rosbags.rosbag2 import StoragePlugin
from rosbags.typesys import Stores, get_typestore
from tqdm import tqdm

from msg_adapters.cdr import message_class
from t2g_core.errors import InputError
from t2g_ros.bag_qos import qos_to_bag, request_for_offers
from t2g_ros.bag_session import ros_node
from t2g_ros.bag_writer import FlushingWriter

__all__ = ["BAG_VERSION", "FLUSH_PERIOD_S", "STORAGES", "RecordSummary", "record"]

STORAGES = {"mcap": StoragePlugin.MCAP, "sqlite3": StoragePlugin.SQLITE3}
#: rosbag2 metadata version 9: what Jazzy's ros2 bag writes (QoS enums as names).
BAG_VERSION = 9
#: Seconds between flushes to disk: a killed recorder loses less than this plus one spin (0.1 s).
FLUSH_PERIOD_S = 0.25
# Graph polls for topics not yet subscribed, seconds.
_DISCOVERY_PERIOD_S = 0.1


@dataclass
class RecordSummary:
    """What a recording wrote: per topic its type and message count."""

    bag: str
    storage: str
    topics: dict[str, dict] = field(default_factory=dict)
    messages: int = 0
    duration_s: float = 0.0
    stopped_by: str = ""


class _Recorder:
    """Subscribes topics as they appear and writes what arrives to an open Writer."""

    def __init__(
        self, node: Node, writer: FlushingWriter, topics: Sequence[str], max_messages: int | None, progress: tqdm
    ):
        self.node, self.writer, self.progress = node, writer, progress
        self.pending = list(dict.fromkeys(topics))
        self.max_messages = max_messages
        self.typestore = get_typestore(Stores.ROS2_JAZZY)
        self.counts: dict[str, int] = {}
        self.types: dict[str, str] = {}
        self.total = 0
        self.full = False
        self._subscriptions = []

    def discover(self) -> None:
        """Subscribe each pending topic the graph now shows with a publisher."""
        if not self.pending:
            return
        graph = dict(self.node.get_topic_names_and_types())
        for topic in [t for t in self.pending if t in graph]:
            infos = self.node.get_publishers_info_by_topic(topic)
            if not infos:
                continue  # only subscribers so far: the publisher's QoS is not known yet
            self.pending.remove(topic)
            self._subscribe(topic, graph[topic], [i.qos_profile for i in infos])

    def _subscribe(self, topic: str, types: list[str], offers: list) -> None:
        log = self.node.get_logger()
        msgtype = types[0]
        if len(types) > 1:
            log.warning(f"{topic} is published with several types {types}; recording {msgtype}")
        try:
            cls = message_class(msgtype)
        except InputError as exc:
            log.error(f"not recording {topic}: {exc}")
            return
        if msgtype not in self.typestore.fielddefs:
            log.error(f"not recording {topic}: no message definition for {msgtype} in the ROS 2 Jazzy typestore")
            return
        connection = self.writer.add_connection(
            topic, msgtype, typestore=self.typestore, offered_qos_profiles=[qos_to_bag(q) for q in offers]
        )
        self.counts[topic], self.types[topic] = 0, msgtype

        def on_message(raw: bytes, info: dict) -> None:
            if self.full:
                return
            # The middleware's receive time, as ros2 bag stamps: a callback that runs late (a busy
            # executor, a descheduled process) then does not squeeze the stream's timing together.
            stamp = info.get("received_timestamp") or self.node.get_clock().now().nanoseconds
            self.writer.write(connection, stamp, raw)
            self.counts[topic] += 1
            self.total += 1
            self.progress.update(1)
            self.full = self.max_messages is not None and self.total >= self.max_messages

        qos = request_for_offers(offers)
        self._subscriptions.append(self.node.create_subscription(cls, topic, on_message, qos, raw=True))
        log.info(
            f"subscribed to {topic} [{msgtype}] {qos.reliability.name.lower()} {qos.durability.name.lower()}"
        )


def _resolve(node: Node, topic: str) -> str:
    """The fully qualified name of ``topic`` in the node's namespace."""
    try:
        return node.resolve_topic_name(topic)
    except RuntimeError as exc:  # rclpy's RCLError names the broken rule
        raise InputError(f"invalid topic name {topic!r}: {str(exc).split(', at ')[0]}") from None


def record(
    topics: Sequence[str],
    out: str | Path,
    *,
    storage: str = "mcap",
    duration: float | None = None,
    max_messages: int | None = None,
    ros_args: list[str] | None = None,
) -> RecordSummary:
    """Record ``topics`` into a new bag folder ``out`` until a limit or SIGINT/SIGTERM.

    :param topics: topic names; relative names resolve in the node's namespace.
    :param storage: ``mcap`` (the Jazzy default) or ``sqlite3``.
    :param duration: stop after this many seconds (from start), if given.
    :param max_messages: stop after this many messages over all topics, if given.
    :raises InputError: no topics, an existing ``out``, an unknown storage or bad limits.
    """
    out = Path(out)
    if not topics:
        raise InputError("give at least one topic to record (--topics T [T ...])")
    if storage not in STORAGES:
        raise InputError(f"unknown storage {storage!r}; use one of {sorted(STORAGES)}")
    if out.exists():
        raise InputError(f"{out} exists; give a new bag path (a bag is a folder that must not exist yet)")
    if duration is not None and duration <= 0:
        raise InputError(f"--duration must be positive seconds, got {duration}")
    if max_messages is not None and max_messages < 1:
        raise InputError(f"--max-messages must be at least 1, got {max_messages}")
    if not out.parent.is_dir():
        raise InputError(f"the folder {out.parent} for the bag does not exist")

    summary = RecordSummary(bag=str(out), storage=storage)
    with ros_node("t2g_bag_recorder", ros_args) as (node, executor, stop):
        names = [_resolve(node, t) for t in topics]
        writer = FlushingWriter(out, version=BAG_VERSION, storage_plugin=STORAGES[storage])
        writer.open()
        start = time.monotonic()
        try:
            with tqdm(desc="recording", unit="msg", disable=None) as progress:
                recorder = _Recorder(node, writer, names, max_messages, progress)
                node.get_logger().info(
                    f"recording to {out}; waiting for {', '.join(names)}; "
                    f"flushed every {FLUSH_PERIOD_S} s (if killed: t2g bag reindex {out})"
                )
                next_poll = next_flush = start
                while not summary.stopped_by:
                    now = time.monotonic()
                    if now >= next_poll:
                        recorder.discover()
                        next_poll = now + _DISCOVERY_PERIOD_S
                    if now >= next_flush:
                        writer.flush()
                        next_flush = now + FLUSH_PERIOD_S
                    executor.spin_once(timeout_sec=_DISCOVERY_PERIOD_S)
                    if stop.is_set():
                        summary.stopped_by = "signal"
                    elif recorder.full:
                        summary.stopped_by = "max_messages"
                    elif duration is not None and time.monotonic() - start >= duration:
                        summary.stopped_by = "duration"
        finally:
            writer.close()
        if recorder.pending:
            node.get_logger().warning(f"never saw a publisher on {', '.join(recorder.pending)}")
    summary.duration_s = round(time.monotonic() - start, 3)
    summary.topics = {t: {"type": recorder.types[t], "messages": n} for t, n in recorder.counts.items()}
    summary.messages = recorder.total
    return summary
