"""``t2g bag info``: the fields of ``ros2 bag info``, checked against what rosbags reads."""
from __future__ import annotations

import json
import re

import pytest
from rosbags.rosbag2 import Reader, StoragePlugin, Writer

from t2g_core.cli import main
from t2g_core.errors import InputError
from t2g_ros.bag_info import bag_info, format_info


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_info_fields_match_the_bag(tmp_path, demo_script, storage):
    bag = demo_script.write_demo_bag(tmp_path / "demo", num_clouds=4, storage=storage)
    info = bag_info(bag)
    with Reader(bag) as reader:
        stamps = [t for _, t, _ in reader.messages()]
        topics = [{"topic": c.topic, "type": c.msgtype, "count": c.msgcount,
                   "serialization_format": c.ext.serialization_format} for c in reader.connections]
    (storage_file,) = [p for p in bag.iterdir() if p.name != "metadata.yaml"]
    assert info.files == [storage_file.name] and info.bag_size_bytes == storage_file.stat().st_size
    assert info.storage_id == storage and info.messages == len(stamps) == 5
    assert (info.start_ns, info.end_ns, info.duration_ns) == (stamps[0], stamps[-1], stamps[-1] - stamps[0])
    assert info.topics == topics and [t["count"] for t in topics] == [4, 1]
    assert info.services == []


def test_info_text_has_the_ros2_bag_info_lines(tmp_path, demo_script):
    info = bag_info(demo_script.write_demo_bag(tmp_path / "demo", num_clouds=2))
    text = format_info(info)
    labels = [line.split(":")[0] for line in text.splitlines() if not line.startswith(" ")]
    assert labels == ["Files", "Bag size", "Storage id", "ROS Distro", "Duration", "Start", "End", "Messages",
                      "Topic information", "Service", "Service information"]
    assert re.search(r"^Bag size: +\d+\.\d KiB$", text, re.M)
    assert f"Duration:          {info.duration_ns // 10**9}.{info.duration_ns % 10**9:09d}s" in text
    sec, ns = divmod(info.start_ns, 10**9)
    assert re.search(rf"^Start: +\w{{3}} \d\d \d{{4}} \d\d:\d\d:\d\d\.{ns:09d} \({sec}\.{ns:09d}\)$", text, re.M)
    assert ("Topic information: Topic: /object_cloud | Type: sensor_msgs/msg/PointCloud2 | Count: 2 | "
            "Serialization Format: cdr\n                   Topic: /grasp_prompt | Type: std_msgs/msg/String | "
            "Count: 1 | Serialization Format: cdr") in text
    assert "Messages:          3" in text and "Service:           0" in text


def test_service_events_are_listed_as_services(tmp_path):
    with Writer(tmp_path / "srv", version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conn = writer.add_connection("/add_two_ints/_service_event", "example_interfaces/srv/AddTwoInts_Event",
                                     msgdef="int64 a", rihs01="RIHS01_" + "0" * 64)
        for t in (1, 2):
            writer.write(conn, t, b"\0\1\0\0" + bytes(8))
    info = bag_info(tmp_path / "srv")
    assert info.topics == []
    assert info.services == [{"service": "/add_two_ints", "type": "example_interfaces/srv/AddTwoInts",
                              "event_count": 2, "serialization_format": "cdr"}]
    assert "Service:           1" in format_info(info)


def test_info_cli_text_and_json(tmp_path, demo_script, capsys):
    bag = demo_script.write_demo_bag(tmp_path / "demo", num_clouds=2)
    assert main(["bag", "info", str(bag)]) == 0
    assert capsys.readouterr().out == format_info(bag_info(bag)) + "\n"
    assert main(["bag", "info", str(bag), "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["messages"] == 3 and data["storage_id"] == "mcap"
    assert [t["topic"] for t in data["topics"]] == ["/object_cloud", "/grasp_prompt"]
    assert set(data) >= {"files", "bag_size_bytes", "duration_ns", "start_ns", "end_ns"}


def test_info_without_metadata_says_to_reindex(tmp_path, demo_script, capsys):
    bag = demo_script.write_demo_bag(tmp_path / "demo", num_clouds=1)
    (bag / "metadata.yaml").unlink()
    with pytest.raises(InputError, match="no metadata.yaml .*t2g bag reindex"):
        bag_info(bag)
    assert main(["bag", "info", str(tmp_path / "nope")]) == 2
    assert "is not a bag folder" in capsys.readouterr().err
