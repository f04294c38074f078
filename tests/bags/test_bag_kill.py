"""Real processes: a recorder killed mid-recording loses at most its last second.

A camera-like publisher process streams 10 Hz PointCloud2s into ``t2g bag
record``; the recorder is SIGKILLed after at least 6 s, then ``t2g bag
reindex`` makes the bag readable and rosbags reads back the exact bytes that
were published, in order. A 20-message bag played into the recorder is kept
whole whether the recorder is stopped with SIGINT or killed.
"""
from __future__ import annotations

import hashlib
import json
import shutil
import signal
import sys
import tempfile
from pathlib import Path

import pytest

from msg_adapters.cdr import from_cdr
from t2g_core.errors import InputError
from t2g_ros.bag_reindex import reindex

pytestmark = pytest.mark.ros

HERE = Path(__file__).parent
RATE_HZ = 10
KILL_AFTER = 60  # clouds sent before the kill: 6 s at 10 Hz


def _sent(path: Path) -> list[tuple[int, int, str]]:
    """(index, length, sha256) of each cloud the publisher has sent so far."""
    if not path.exists():
        return []
    rows = [line.split() for line in path.read_text().splitlines()]
    return [(int(i), int(n), h) for i, n, h in rows]


def _on_disk(bag: Path) -> int:
    """Messages a kill right now would leave: reindex a copy of the live bag."""
    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp) / bag.name
        try:
            shutil.copytree(bag, copy)
            return reindex(copy).messages
        except (InputError, OSError):  # caught mid-write or before the first flush: look again
            return 0


def _stop(graph, recorder, how: signal.Signals) -> None:
    recorder.send_signal(how)
    code = graph.finish(recorder)
    assert code == (-signal.SIGKILL if how == signal.SIGKILL else 0), graph.log(recorder.name)


def _reindex(graph, bag: Path) -> dict:
    out = graph.tmp / "reindex.json"
    assert graph.finish(graph.t2g("bag", "reindex", bag, "--json", out, name="reindex"), 60) == 0, graph.log("reindex")
    return json.loads(out.read_text())


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_sigkill_mid_stream_then_reindex_keeps_all_but_the_last_second(graph, bags, storage):
    g = graph
    bag, sent_path = g.tmp / "killed", g.tmp / "sent.txt"
    recorder = g.t2g("bag", "record", "--topics", "object_cloud", "--out", bag, "--storage", storage, name="record")
    g.wait_for_log("record", "recording to")
    publisher = g.start([sys.executable, str(HERE / "stream_publisher.py"), str(sent_path), str(RATE_HZ), "1000"],
                        "stream")
    g.wait_until(lambda: len(_sent(sent_path)) >= KILL_AFTER, f"{KILL_AFTER} clouds sent", timeout=60)
    _stop(g, recorder, signal.SIGKILL)
    sent = _sent(sent_path)  # clouds sent after the kill count as lost too
    publisher.send_signal(signal.SIGINT)
    assert g.finish(publisher) == 0, g.log("stream")
    assert not (bag / "metadata.yaml").exists()

    summary = _reindex(g, bag)
    messages, connections = bags.read(bag)
    assert connections["/object_cloud"].msgtype == "sensor_msgs/msg/PointCloud2"
    kept = []
    for topic, msgtype, _, raw in messages:
        assert topic == "/object_cloud"
        index = int(from_cdr(raw, msgtype).header.frame_id.removeprefix("cam_"))
        _, length, digest = sent[index]
        assert hashlib.sha256(raw[:length]).hexdigest() == digest, index  # the published bytes, unchanged
        kept.append(index)
    assert kept == sorted(set(kept)), "in order, none twice"
    assert summary["messages"] == len(kept) and summary["storage"] == storage
    stamps = [m[2] for m in messages]
    assert stamps[-1] - stamps[0] >= 5e9  # at least 5 s of the stream were recorded
    share = len(kept) / len(sent)
    print(f"{storage}: kept {len(kept)} of {len(sent)} clouds sent before the kill ({share:.1%})")
    assert share >= 0.9, (len(kept), len(sent))


@pytest.mark.parametrize("how", [signal.SIGINT, signal.SIGKILL], ids=["sigint", "sigkill"])
def test_a_played_20_message_bag_is_kept_whole(graph, bags, demo_script, how):
    g = graph
    source = demo_script.write_demo_bag(g.tmp / "demo", num_clouds=19)  # 19 clouds, then a prompt
    played, _ = bags.read(source)
    assert len(played) == 20
    bag = g.tmp / "recorded"
    recorder = g.t2g("bag", "record", "--topics", "object_cloud", "grasp_prompt", "--out", bag, name="record")
    g.wait_for_log("record", "recording to")
    player = g.t2g("bag", "play", source, "--wait-for-subscribers", 30, "--start-delay", 0.5, name="play")
    assert g.finish(player, 60) == 0, g.log("play")
    g.wait_until(lambda: _on_disk(bag) == 20, "all 20 messages on disk", timeout=30, period=0.2)
    _stop(g, recorder, how)
    if how == signal.SIGKILL:
        assert not (bag / "metadata.yaml").exists()
        assert _reindex(g, bag)["messages"] == 20
    recorded, _ = bags.read(bag)
    assert [(m[0], m[1], m[3][: len(p[3])]) for m, p in zip(recorded, played)] == [(p[0], p[1], p[3]) for p in played]
    assert len(recorded) == 20
