"""``t2g bag reindex``: make a bag whose recorder died readable again, like ``ros2 bag reindex``.

A recorder killed mid-recording leaves its storage files without metadata.yaml;
an mcap file also lacks its summary and footer, and may end in a cut record.
:func:`reindex` keeps every complete record:

- mcap: a file that does not end in a valid footer is rewritten (under the
  same name, replaced atomically, with uncompressed chunks) from its complete
  chunks and records, with a fresh summary and footer, as ``mcap recover``
  does; a cut record at the end and chunks that fail their size or CRC check
  are dropped and counted in ``dropped_bytes``.
- sqlite3: opening the database rolls back the transaction that was open when
  the recorder died (its hot journal); committed messages stay.

Then metadata.yaml is written from what the files hold (rosbag2 version 9,
what Jazzy's ``ros2 bag`` and rosbags read), and the bag is read back with
rosbags to check it. No ROS install is needed.
"""
from __future__ import annotations

import os
import re
import shutil
import sqlite3
import struct
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path
from typing import Any, BinaryIO

from rosbags.interfaces import Connection, ConnectionExtRosbag2
from rosbags.rosbag2 import Reader
from rosbags.rosbag2.enums import CompressionMode
from rosbags.rosbag2.errors import ReaderError
from rosbags.rosbag2.metadata import dump_qos_v9
from rosbags.rosbag2.storage_mcap import (
    McapReader,
    McapWriter,
    Schema,
    decompress,
    get_msgdef,
    get_qos,
    read_bytes,
    read_string,
)
from rosbags.rosbag2.storage_sqlite3 import Sqlite3Reader
from rosbags.typesys import Stores, get_typestore
from ruamel.yaml import YAML

from t2g_core.domain.atomic_file import atomic_path
from t2g_core.errors import InputError

__all__ = ["STORAGE_SUFFIXES", "ReindexSummary", "reindex"]

#: Storage file suffix -> rosbag2 storage identifier.
STORAGE_SUFFIXES = {".mcap": "mcap", ".db3": "sqlite3"}
_MAGIC = b"\x89MCAP0\r\n"
_OP_SCHEMA, _OP_CHANNEL, _OP_MESSAGE, _OP_CHUNK, _OP_DATA_END = 0x03, 0x04, 0x05, 0x06, 0x0F
_BAG_VERSION = 9


@dataclass
class ReindexSummary:
    """What :func:`reindex` found: per topic its type and message count, and what it repaired."""

    bag: str
    storage: str
    files: list[str] = field(default_factory=list)
    messages: int = 0
    topics: dict[str, dict] = field(default_factory=dict)
    recovered_files: list[str] = field(default_factory=list)
    dropped_bytes: int = 0


@dataclass
class _FileStats:
    path: Path
    connections: list[Connection]
    start_ns: int
    end_ns: int
    messages: int


def reindex(bag: str | Path) -> ReindexSummary:
    """Rebuild ``bag/metadata.yaml`` (and a dead recorder's mcap index) from the storage files.

    :param bag: a rosbag2 folder holding ``.mcap`` or ``.db3`` files.
    :raises InputError: not a folder, no storage files, both kinds, or a file
        with no complete record (its recorder died before the first flush).
    """
    bag = Path(bag)
    if not bag.is_dir():
        raise InputError(f"{bag} is not a bag folder; give the folder that holds the .mcap or .db3 files")
    files = _storage_files(bag)
    storage = STORAGE_SUFFIXES[files[0].suffix]
    summary = ReindexSummary(bag=str(bag), storage=storage, files=[f.name for f in files])
    stats = []
    for path in files:
        if storage == "sqlite3":
            stats.append(_sqlite_stats(path))
            continue
        try:
            stats.append(_stats(McapReader(path)))
        except (ReaderError, OSError):  # no valid footer (OSError: shorter than one)
            summary.dropped_bytes += _recover_mcap(path)
            summary.recovered_files.append(path.name)
            stats.append(_stats(McapReader(path)))
    metadata = _metadata(storage, stats)
    _write_yaml(bag / "metadata.yaml", {"rosbag2_bagfile_information": metadata})
    with Reader(bag):  # rosbags opens the metadata and every storage file
        pass
    summary.messages = metadata["message_count"]
    summary.topics = {
        t["topic_metadata"]["name"]: {"type": t["topic_metadata"]["type"], "messages": t["message_count"]}
        for t in metadata["topics_with_message_count"]
    }
    return summary


def _storage_files(bag: Path) -> list[Path]:
    """The bag's storage files in split order (``name_0``, ``name_1``, ...), all of one kind."""
    files = [p for p in bag.iterdir() if p.is_file() and p.suffix in STORAGE_SUFFIXES]
    if not files:
        raise InputError(f"{bag} holds no .mcap or .db3 file; is it a rosbag2 bag folder?")
    kinds = {p.suffix for p in files}
    if len(kinds) > 1:
        raise InputError(f"{bag} holds both {' and '.join(sorted(kinds))} files; a bag has one storage kind")
    for path in files:
        if path.stat().st_size == 0:
            raise InputError(f"{path} is empty: its recorder died before writing anything; nothing to recover")
    return sorted(files, key=lambda p: [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", p.name)])


def _stats(reader: McapReader | Sqlite3Reader) -> _FileStats:
    """Connections and counts of one storage file, read by its rosbags reader."""
    reader.open()
    try:
        meta = reader.metadata
        count = meta.message_count
        # rosbags' end time is exclusive.
        return _FileStats(Path(reader.path), list(reader.connections), meta.start_time if count else 0,
                          meta.end_time - 1 if count else 0, count)
    finally:
        reader.close()


def _sqlite_stats(path: Path) -> _FileStats:
    """Connections and counts of an sqlite3 file, after rolling back a dead writer's open transaction."""
    try:
        # A read-write open rolls back a hot journal; rosbags opens the file immutable and would not.
        with sqlite3.connect(path) as conn:
            (check,) = conn.execute("PRAGMA quick_check").fetchone()
        conn.close()
    except sqlite3.DatabaseError as exc:
        raise InputError(f"{path} is not a readable sqlite3 database ({exc}); is it still being recorded?") from None
    if check != "ok":
        raise InputError(f"{path} is damaged (sqlite quick_check: {check})")
    try:
        return _stats(Sqlite3Reader(path))
    except ReaderError as exc:
        raise InputError(f"{path}: {exc} (its recorder died before creating the bag's tables?)") from None


def _records(bio: BinaryIO, end: int) -> Iterator[tuple[int, bytes]]:
    """(opcode, body) of each complete record from ``bio``'s position to ``end``.

    Stops before a cut record, with ``bio`` at its start.
    """
    while (at := bio.tell()) + 9 <= end:
        op, length = struct.unpack("<BQ", bio.read(9))
        if at + 9 + length > end:
            bio.seek(at)
            return
        yield op, bio.read(length)


def _chunk_records(body: bytes) -> bytes:
    """The records inside a chunk record's body (decompressed, CRC checked; ReaderError if bad)."""
    rec = BytesIO(body)
    _, _, size, crc = struct.unpack("<QQQI", rec.read(28))
    compression = read_string(rec)
    (length,) = struct.unpack("<Q", rec.read(8))
    return decompress(rec.read(length), compression, size, crc)


class _Recovery:
    """Copies schemas, channels and messages of a cut mcap file into a rosbags McapWriter."""

    def __init__(self, writer: McapWriter):
        self.writer = writer
        self.schemas: dict[int, Schema] = {}
        self.connections: dict[int, Connection] = {}
        self.types: set[str] = set()
        self.start, self.end, self.count = 2**63 - 1, 0, 0

    def add(self, op: int, body: bytes) -> None:
        rec = BytesIO(body)
        if op == _OP_SCHEMA:
            (sid,) = struct.unpack("<H", rec.read(2))
            self.schemas[sid] = Schema(sid, read_string(rec), read_string(rec), read_string(rec))
        elif op == _OP_CHANNEL:
            cid, sid = struct.unpack("<HH", rec.read(4))
            topic, encoding, meta = read_string(rec), read_string(rec), read_bytes(rec)
            schema = self.schemas.get(sid)
            conn = Connection(
                cid, topic, schema.name if schema else "", get_msgdef(schema), "", 0,
                ConnectionExtRosbag2(encoding, get_qos(meta)), None,
            )
            if not conn.msgtype or cid in self.connections:
                return  # schemaless channels have no type for a rosbag2 bag; repeats are copies
            if conn.msgtype not in self.types:
                self.writer.add_msgtype(conn)
                self.types.add(conn.msgtype)
            self.writer.add_connection(conn, _qos_text(meta))
            self.connections[cid] = conn
        elif op == _OP_MESSAGE:
            cid, _, log_time, _ = struct.unpack("<HIQQ", rec.read(22))
            if cid in self.connections:
                self.writer.write(self.connections[cid], log_time, rec.read())
                self.start, self.end, self.count = min(self.start, log_time), max(self.end, log_time), self.count + 1


def _qos_text(meta: bytes) -> str:
    """The ``offered_qos_profiles`` value of an mcap channel's metadata map, as stored."""
    rec = BytesIO(meta)
    while rec.tell() < len(meta):
        key, value = read_string(rec), read_string(rec)
        if key == "offered_qos_profiles":
            return value
    return ""


def _recover_mcap(path: Path) -> int:
    """Rewrite ``path`` from its complete records with an index and footer; return the bytes dropped."""
    size = path.stat().st_size
    tmp = Path(tempfile.mkdtemp(prefix=".reindex_", dir=path.parent))
    writer = McapWriter(tmp, CompressionMode.NONE)
    try:
        recovery = _Recovery(writer)
        dropped = 0
        with path.open("rb") as bio:
            if bio.read(8) != _MAGIC:
                raise InputError(f"{path} is not an mcap file (no MCAP magic at its start)")
            for op, body in _records(bio, size):
                if op == _OP_DATA_END:
                    break
                if op != _OP_CHUNK:
                    recovery.add(op, body)
                    continue
                try:
                    inner = _chunk_records(body)
                except (ReaderError, struct.error):
                    dropped += 9 + len(body)  # a corrupt chunk: skip it, keep the ones after
                    continue
                inner_bio = BytesIO(inner)
                for inner_op, inner_body in _records(inner_bio, len(inner)):
                    recovery.add(inner_op, inner_body)
            else:
                dropped += size - bio.tell()
        if not recovery.connections:
            raise InputError(f"{path} holds no complete channel record: its recorder died before the first flush")
        file_meta = _metadata("mcap", [_FileStats(path, list(recovery.connections.values()),
                                                  recovery.start if recovery.count else 0,
                                                  recovery.end, recovery.count)])
        writer.close(_BAG_VERSION, _yaml_text(file_meta))
        os.replace(writer.path, path)
        return dropped
    except BaseException:
        writer.abort()
        raise
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _metadata(storage: str, stats: list[_FileStats]) -> dict[str, Any]:
    """rosbag2 (version 9) ``rosbag2_bagfile_information`` for the files ``stats``."""
    hashes = get_typestore(Stores.ROS2_JAZZY)
    topics: dict[tuple[str, str], dict[str, Any]] = {}
    for s in stats:
        for c in s.connections:
            entry = topics.setdefault((c.topic, c.msgtype), {
                "topic_metadata": {
                    "name": c.topic,
                    "type": c.msgtype,
                    "serialization_format": c.ext.serialization_format,
                    "offered_qos_profiles": dump_qos_v9(c.ext.offered_qos_profiles),
                    "type_description_hash": c.digest or (
                        hashes.hash_rihs01(c.msgtype) if c.msgtype in hashes.fielddefs else ""
                    ),
                },
                "message_count": 0,
            })
            entry["message_count"] += c.msgcount
    counted = [s for s in stats if s.messages]
    start = min((s.start_ns for s in counted), default=0)
    end = max((s.end_ns for s in counted), default=0)
    return {
        "version": _BAG_VERSION,
        "storage_identifier": storage,
        "relative_file_paths": [s.path.name for s in stats],
        "duration": {"nanoseconds": end - start},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": sum(s.messages for s in stats),
        "topics_with_message_count": list(topics.values()),
        "compression_format": "",
        "compression_mode": "",
        "files": [
            {
                "path": s.path.name,
                "starting_time": {"nanoseconds_since_epoch": s.start_ns},
                "duration": {"nanoseconds": s.end_ns - s.start_ns},
                "message_count": s.messages,
            }
            for s in stats
        ],
        "custom_data": None,
        "ros_distro": "rosbags",
    }


def _yaml_text(data: Any) -> str:
    yaml = YAML(typ="safe")
    yaml.default_flow_style = False
    out = BytesIO()
    yaml.dump(data, out)
    return out.getvalue().decode()


def _write_yaml(path: Path, data: Any) -> None:
    """Write ``data`` as YAML to ``path`` atomically (a reader never sees half a file)."""
    with atomic_path(path) as tmp:
        tmp.write_text(_yaml_text(data), "utf8")
