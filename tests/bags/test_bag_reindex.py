"""``t2g bag reindex`` on bags whose writer died: what was flushed is read back, byte for byte.

A copy of a bag folder taken while its FlushingWriter is still open holds
exactly what a SIGKILL would leave on disk (the OS has every written byte;
the writer's unflushed chunk or transaction is only in its memory).
"""
from __future__ import annotations

import json
import shutil
import struct
from pathlib import Path

import pytest
from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin
from rosbags.typesys import Stores, get_typestore

from t2g_core.cli import main
from t2g_core.errors import InputError
from t2g_ros.bag_info import bag_info
from t2g_ros.bag_reindex import reindex
from t2g_ros.bag_writer import FlushingWriter

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
PLUGINS = {"mcap": StoragePlugin.MCAP, "sqlite3": StoragePlugin.SQLITE3}
SUFFIX = {"mcap": ".mcap", "sqlite3": ".db3"}


def _string(i: int) -> bytes:
    """CDR of std_msgs/String ``msg<i>`` (little endian)."""
    text = f"msg{i}".encode() + b"\0"
    return b"\0\1\0\0" + struct.pack("<I", len(text)) + text


class _Bag:
    """A FlushingWriter and the messages written to it, in order."""

    def __init__(self, path: Path, storage: str, *, zstd_chunks: bool = False):
        self.path, self.storage = path, storage
        self.writer = FlushingWriter(path, version=9, storage_plugin=PLUGINS[storage])
        if zstd_chunks:
            self.writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
        self.writer.open()
        self.connections = {}
        self.written: list[tuple[str, int, bytes]] = []

    def write(self, topic: str, n: int) -> None:
        if topic not in self.connections:
            self.connections[topic] = self.writer.add_connection(topic, "std_msgs/msg/String", typestore=TYPESTORE)
        for _ in range(n):
            i = len(self.written)
            self.written.append((topic, 10**9 + i * 10**8, _string(i)))
            self.writer.write(self.connections[topic], *self.written[-1][1:])

    def snapshot(self, name: str) -> Path:
        """A copy of the folder now: what a killed writer would leave."""
        return Path(shutil.copytree(self.path, self.path.parent / name))

    @property
    def file(self) -> Path:
        return self.path / f"{self.path.name}{SUFFIX[self.storage]}"


def _read(bags, bag: Path) -> list[tuple[str, int, bytes]]:
    return [(m[0], m[2], m[3]) for m in bags.read(bag)[0]]


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_reindex_keeps_what_was_flushed(tmp_path, bags, storage):
    bag = _Bag(tmp_path / "live", storage)
    bag.write("/a", 10)
    bag.writer.flush()
    bag.write("/b", 3)  # not flushed: lost by a kill
    killed = bag.snapshot("killed")
    assert not (killed / "metadata.yaml").exists()

    summary = reindex(killed)
    assert summary.messages == 10 and summary.topics == {"/a": {"type": "std_msgs/msg/String", "messages": 10}}
    assert summary.recovered_files == ([bag.file.name] if storage == "mcap" else [])
    assert _read(bags, killed) == bag.written[:10]
    info = bag_info(killed)
    assert (info.messages, info.start_ns, info.end_ns) == (10, 10**9, 10**9 + 9 * 10**8)

    bag.writer.close()  # the same bag closed cleanly: reindex gives rosbags' own metadata
    closed = bag_info(bag.path)
    (bag.path / "metadata.yaml").unlink()
    assert reindex(bag.path).messages == 13 and _read(bags, bag.path) == bag.written
    assert bag_info(bag.path) == closed


def test_reindex_drops_a_cut_chunk_and_skips_a_corrupt_one(tmp_path, bags):
    bag = _Bag(tmp_path / "live", "mcap")
    ends = []
    for _ in range(3):
        bag.write("/a", 5)
        bag.writer.flush()
        ends.append(bag.file.stat().st_size)
    cut = bag.snapshot("cut")
    with open(cut / bag.file.name, "r+b") as f:
        f.truncate((ends[1] + ends[2]) // 2)  # a kill in the middle of writing the third chunk
    summary = reindex(cut)
    assert summary.messages == 10 and summary.dropped_bytes == (ends[1] + ends[2]) // 2 - ends[1]
    assert _read(bags, cut) == bag.written[:10]

    corrupt = bag.snapshot("corrupt")
    with open(corrupt / bag.file.name, "r+b") as f:
        f.seek(ends[0] + 1 + 8 + 24)  # the second chunk record's CRC field (opcode, length, 3 x u64)
        f.write(struct.pack("<I", 1))
    summary = reindex(corrupt)
    assert summary.messages == 10 and summary.dropped_bytes > 0
    assert _read(bags, corrupt) == bag.written[:5] + bag.written[10:15]
    bag.writer.close()


def test_reindex_reads_compressed_chunks(tmp_path, bags):
    bag = _Bag(tmp_path / "live", "mcap", zstd_chunks=True)
    bag.write("/a", 6)
    bag.writer.flush()
    bag.write("/a", 2)
    killed = bag.snapshot("killed")
    bag.writer.close()
    assert reindex(killed).messages == 6
    assert _read(bags, killed) == bag.written[:6]


def test_reindex_rebuilds_a_split_bag(tmp_path, bags):
    """Two storage files (as ros2 bag record --max-bag-size writes them), in split order."""
    parts = []
    for k in range(2):
        part = _Bag(tmp_path / f"part_{k}", "mcap")
        part.write("/a", 4 + k)
        part.writer.close()
        parts.append(part)
    split = tmp_path / "split"
    split.mkdir()
    for k, part in enumerate(parts):
        shutil.copy(part.file, split / f"split_{k}.mcap")
    summary = reindex(split)
    assert summary.files == ["split_0.mcap", "split_1.mcap"] and summary.messages == 9
    info = bag_info(split)
    assert info.files == summary.files and info.topics[0]["count"] == 9
    assert len(_read(bags, split)) == 9


def test_reindex_cli_json(tmp_path, capsys):
    bag = _Bag(tmp_path / "live", "mcap")
    bag.write("/a", 4)
    bag.writer.flush()
    killed = bag.snapshot("killed")
    bag.writer.close()
    assert main(["bag", "reindex", str(killed), "--json", "-"]) == 0
    out, err = capsys.readouterr()
    data = json.loads(out)
    assert data["messages"] == 4 and data["recovered_files"] == ["live.mcap"] and data["storage"] == "mcap"
    assert "4 messages (/a: 4)" in err and "rewrote live.mcap" in err


def _empty(tmp_path: Path) -> Path:
    (tmp_path / "empty").mkdir()
    (tmp_path / "empty" / "empty.mcap").touch()
    return tmp_path / "empty"


def _mixed(tmp_path: Path) -> Path:
    (tmp_path / "mixed").mkdir()
    for name in ("a.mcap", "a.db3"):
        (tmp_path / "mixed" / name).write_bytes(b"x")
    return tmp_path / "mixed"


def _not_mcap(tmp_path: Path) -> Path:
    (tmp_path / "fake").mkdir()
    (tmp_path / "fake" / "fake.mcap").write_bytes(b"not an mcap file at all, just text" * 3)
    return tmp_path / "fake"


def _not_sqlite(tmp_path: Path) -> Path:
    (tmp_path / "fake").mkdir()
    (tmp_path / "fake" / "fake.db3").write_bytes(b"not a database, just text" * 100)
    return tmp_path / "fake"


def _header_only(tmp_path: Path) -> Path:
    bag = _Bag(tmp_path / "live", "mcap")
    bag.writer.storage.bio.flush()  # the file header, but no chunk yet
    killed = bag.snapshot("header_only")
    bag.writer.close()
    return killed


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda tmp: tmp / "missing", "is not a bag folder"),
        (lambda tmp: tmp, "holds no .mcap or .db3 file"),
        (_empty, "is empty: its recorder died before writing anything"),
        (_mixed, "holds both .db3 and .mcap files"),
        (_not_mcap, "is not an mcap file"),
        (_not_sqlite, "is not a readable sqlite3 database"),
        (_header_only, "no complete channel record"),
    ],
)
def test_reindex_errors_say_what_is_wrong(tmp_path, make, match):
    with pytest.raises(InputError, match=match):
        reindex(make(tmp_path))
