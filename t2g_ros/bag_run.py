"""``t2g bag run``: replay a bag's clouds and prompts through the pipeline, without DDS.

Reads ``object_cloud`` (PointCloud2) and ``grasp_prompt`` (String) from BAG in
bag-time order. Each prompt runs on the latest cloud recorded at most
``max_cloud_age_s`` before it, else on the first cloud within
``cloud_wait_timeout_s`` after it (the grasp node's rule, in bag time), and is
handled as the grasp node handles it (:func:`msg_adapters.grasp_request.serve`,
with the node's settings, request ids and status). The new bag holds every
input message unchanged plus the node's outputs
(:data:`msg_adapters.grasp_request.OUTPUTS`), stamped at the prompt's bag
time plus the real processing time, with the node's QoS.
"""
from __future__ import annotations

import bisect
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from builtin_interfaces.msg import Time
from rosbags.rosbag2 import Reader, Writer
from rosbags.typesys import Stores, get_typestore
from std_msgs.msg import Header, String

from msg_adapters.cdr import from_cdr, message_class, to_cdr
from msg_adapters.grasp_request import OUTPUTS, RequestOptions, Synthesizer, failure, no_cloud_error, output_header, serve
from t2g_core.errors import InputError
from t2g_ros import params, qos
from t2g_ros.bag_qos import qos_to_bag
from t2g_ros.bag_record import BAG_VERSION, STORAGES

#: The request settings of a replay: the grasp node's, with a fixed seed (replays repeat).
REPLAY_OPTIONS = RequestOptions(seed=0)


@dataclass
class RunSummary:
    """What a replay did: requests answered (ok or not) and the bag written."""

    bag: str
    storage: str
    requests: int = 0
    ok: int = 0
    failed: int = 0
    topics: dict[str, dict] = field(default_factory=dict)
    messages: int = 0
    latency_s: list[float] = field(default_factory=list)


def _topic(ns: str, name: str) -> str:
    return f"{ns.rstrip('/')}/{name}" if ns else f"/{name}"


def run_bag(bag: str | Path, out: str | Path, pipeline: Synthesizer, *, cloud_topic: str = "/object_cloud",
            prompt_topic: str = "/grasp_prompt", namespace: str = "", storage: str = "mcap",
            **settings: Any) -> RunSummary:
    """Replay ``bag`` through ``pipeline`` (a ``Text2Grasp``) into the new bag ``out`` (must not exist).

    ``settings``: grasp node parameters that are :class:`RequestOptions` fields (``num_grasps``,
    ``seed``, ``max_points``, ...), checked as the node checks them; None keeps
    :data:`REPLAY_OPTIONS`' value.
    """
    names = {f for f in RequestOptions.__dataclass_fields__}
    unknown = sorted(set(settings) - names)
    if unknown:
        raise InputError(f"unknown settings {unknown}; known: {', '.join(sorted(names))}")
    options = replace(REPLAY_OPTIONS, **params.checked(
        params.GRASP_PARAMS, {k: v for k, v in settings.items() if v is not None})).validated()
    bag, out = Path(bag), Path(out)
    if not bag.exists():
        raise InputError(f"no bag at {bag}")
    if out.exists():
        raise InputError(f"{out} exists; give a new bag path")
    if storage not in STORAGES:
        raise InputError(f"storage must be one of {', '.join(STORAGES)}")
    typestore = get_typestore(Stores.ROS2_JAZZY)
    summary = RunSummary(bag=str(out), storage=storage)
    with Reader(bag) as reader:
        conns = list(reader.connections)
        records = [(c.topic, c.msgtype, t, bytes(raw)) for c, t, raw in reader.messages()]
    clouds = [(t, raw) for topic, _, t, raw in records if topic == cloud_topic]
    if not any(topic == prompt_topic for topic, *_ in records):
        raise InputError(f"the bag has no {prompt_topic} messages; topics: {sorted({c.topic for c in conns})}")
    cloud_times = [t for t, _ in clouds]
    cloud_cls = message_class("sensor_msgs/msg/PointCloud2")

    writer = Writer(out, version=BAG_VERSION, storage_plugin=STORAGES[storage])
    with writer:
        wconn = {c.topic: writer.add_connection(c.topic, c.msgtype, typestore=typestore,
                                                offered_qos_profiles=list(c.ext.offered_qos_profiles))
                 for c in conns}
        oconn = {o.topic: writer.add_connection(_topic(namespace, o.topic), o.msgtype, typestore=typestore,
                                                offered_qos_profiles=[qos_to_bag(qos.output_qos(o.latched))])
                 for o in OUTPUTS}
        outputs: list[tuple[int, str, bytes]] = []
        for topic, _, t, raw in records:
            outputs.append((t, topic, raw))
            if topic != prompt_topic:
                continue
            summary.requests += 1
            req_id = f"{params.GRASP_NODE_NAME}-{summary.requests}"
            prompt = from_cdr(raw, String).data
            start = time.perf_counter()
            i = bisect.bisect_right(cloud_times, t)
            picked = _pick_cloud(cloud_times, i, t, options)
            if picked is None:
                latest = from_cdr(clouds[i - 1][1], cloud_cls).header if i else None
                header = output_header(latest, options.default_frame_id) if latest is not None else \
                    Header(stamp=Time(sec=t // 10**9, nanosec=t % 10**9), frame_id=options.default_frame_id)
                age = (t - cloud_times[i - 1]) / 1e9 if i else None
                reply = failure(req_id, prompt, header, no_cloud_error(cloud_topic, options, age))
            else:
                reply = serve(pipeline, from_cdr(clouds[picked][1], cloud_cls), prompt, req_id, options)
            elapsed = time.perf_counter() - start
            summary.ok += reply.ok
            summary.failed += not reply.ok
            summary.latency_s.append(elapsed)
            stamp = t + round(elapsed * 1e9)
            outputs += [(stamp, oconn[k].topic, msg if isinstance(msg, bytes) else to_cdr(msg))
                        for k, msg in reply.outputs(elapsed, params.GRASP_NODE_NAME)]
        by_topic = {**wconn, **{c.topic: c for c in oconn.values()}}
        for stamp, topic, data in sorted(outputs, key=lambda x: x[0]):
            writer.write(by_topic[topic], stamp, data)
            entry = summary.topics.setdefault(topic, {"type": by_topic[topic].msgtype, "messages": 0})
            entry["messages"] += 1
            summary.messages += 1
    return summary


def _pick_cloud(times: list[int], i: int, t: int, options: RequestOptions) -> int | None:
    """Index of the latest cloud at most max_cloud_age_s before t, else of the first within
    cloud_wait_timeout_s after (bag ns; ``i``: the clouds at or before t); None when neither."""
    if i > 0 and t - times[i - 1] <= options.max_cloud_age_s * 1e9:
        return i - 1
    if i < len(times) and times[i] - t <= options.cloud_wait_timeout_s * 1e9:
        return i
    return None
