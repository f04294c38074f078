"""``t2g bag info``: what a bag holds, with the fields of ``ros2 bag info``.

Read with rosbags from the bag's metadata.yaml and storage files; no ROS
install is needed. Topics named ``<service>/_service_event`` are service
events, listed apart as ``ros2 bag info`` lists them.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from rosbags.rosbag2 import Reader
from rosbags.rosbag2.errors import ReaderError
from ruamel.yaml import YAML

from t2g_core.errors import InputError

__all__ = ["BagInfo", "bag_info", "format_info"]

_SERVICE_EVENT = "/_service_event"


@dataclass
class BagInfo:
    """The fields of ``ros2 bag info``; times in ns since the epoch, sizes in bytes."""

    bag: str
    files: list[str]
    bag_size_bytes: int
    storage_id: str
    ros_distro: str
    duration_ns: int
    start_ns: int
    end_ns: int
    messages: int
    #: One ``{"topic", "type", "count", "serialization_format"}`` per topic.
    topics: list[dict] = field(default_factory=list)
    #: One ``{"service", "type", "event_count", "serialization_format"}`` per recorded service.
    services: list[dict] = field(default_factory=list)


def bag_info(bag: str | Path) -> BagInfo:
    """Read the bag folder ``bag``'s summary from its metadata.yaml, as ``ros2 bag info`` does.

    :raises InputError: no such folder, no metadata.yaml (a bag whose recorder
        died needs ``t2g bag reindex`` first), or a bag rosbags cannot open.
    """
    bag = Path(bag)
    if not bag.is_dir():
        raise InputError(f"{bag} is not a bag folder")
    if not (bag / "metadata.yaml").is_file():
        raise InputError(f"{bag} has no metadata.yaml (did its recorder die?); run: t2g bag reindex {bag}")
    try:
        with Reader(bag):  # the metadata parses and every storage file it names opens
            pass
    except ReaderError as exc:
        raise InputError(f"cannot read the bag {bag}: {exc}") from None
    meta = YAML(typ="safe").load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    count = int(meta["message_count"])
    start = int(meta["starting_time"]["nanoseconds_since_epoch"]) if count else 0
    duration = int(meta["duration"]["nanoseconds"]) if count else 0
    files = [Path(f).name for f in meta["relative_file_paths"]]
    info = BagInfo(
        bag=str(bag),
        files=files,
        bag_size_bytes=sum((bag / f).stat().st_size for f in files),
        storage_id=str(meta["storage_identifier"]),
        ros_distro=str(meta.get("ros_distro") or ""),
        duration_ns=duration,
        start_ns=start,
        end_ns=start + duration,
        messages=count,
    )
    for entry in meta["topics_with_message_count"]:
        topic, n = entry["topic_metadata"], int(entry["message_count"])
        fmt = topic["serialization_format"]
        if topic["name"].endswith(_SERVICE_EVENT):
            info.services.append({"service": topic["name"][: -len(_SERVICE_EVENT)],
                                  "type": topic["type"].removesuffix("_Event"),
                                  "event_count": n, "serialization_format": fmt})
        else:
            info.topics.append({"topic": topic["name"], "type": topic["type"], "count": n,
                                "serialization_format": fmt})
    return info


def format_info(info: BagInfo) -> str:
    """``info`` laid out as ``ros2 bag info`` prints it (local time, like ros2)."""
    pad = " " * 19
    lines = [f"Files:             {(chr(10) + pad).join(info.files)}",
             f"Bag size:          {_size(info.bag_size_bytes)}",
             f"Storage id:        {info.storage_id}",
             f"ROS Distro:        {info.ros_distro}",
             f"Duration:          {info.duration_ns / 1e9:.9f}s",
             f"Start:             {_stamp(info.start_ns)}",
             f"End:               {_stamp(info.end_ns)}",
             f"Messages:          {info.messages}"]
    topics = [f"Topic: {t['topic']} | Type: {t['type']} | Count: {t['count']} | "
              f"Serialization Format: {t['serialization_format']}" for t in info.topics]
    lines.append("Topic information: " + f"\n{pad}".join(topics))
    lines.append(f"Service:           {len(info.services)}")
    services = [f"Service: {s['service']} | Type: {s['type']} | Event Count: {s['event_count']} | "
                f"Serialization Format: {s['serialization_format']}" for s in info.services]
    lines.append("Service information: " + f"\n{pad}  ".join(services))
    return "\n".join(lines)


def _size(n: int) -> str:
    """Bytes as ros2 prints them: ``512 B``, ``2.0 KiB``, ``3.4 MiB``, ..."""
    value, unit = float(n), "B"
    for bigger in ("KiB", "MiB", "GiB"):
        if value < 1024:
            break
        value, unit = value / 1024, bigger
    return f"{n} B" if unit == "B" else f"{value:.1f} {unit}"


def _stamp(ns: int) -> str:
    sec, rest = divmod(ns, 10**9)
    return f"{time.strftime('%b %d %Y %H:%M:%S', time.localtime(sec))}.{rest:09d} ({sec}.{rest:09d})"
