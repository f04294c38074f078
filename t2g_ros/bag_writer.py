"""A rosbags ``Writer`` that can flush: what it flushed survives a killed process.

rosbags keeps an mcap chunk in memory until it reaches 1 MiB and commits an
sqlite3 bag only on close, so a recorder killed with SIGKILL leaves nothing
readable. :meth:`FlushingWriter.flush` writes the open mcap chunk (with its
message index) to the file and fsyncs it, or commits the sqlite3 transaction.
A bag flushed this way and never closed has no summary or metadata.yaml;
``t2g bag reindex`` (:mod:`t2g_ros.bag_reindex`) rebuilds them.
"""
from __future__ import annotations

import os

from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.storage_mcap import McapWriter
from rosbags.rosbag2.storage_sqlite3 import Sqlite3Writer

__all__ = ["FlushingWriter"]


class _FlushingMcap(McapWriter):
    def flush(self) -> None:
        """Close the open chunk (if it holds records), then push the file to disk."""
        if self.chunk.bio.tell():
            self.close_chunk()
        self.bio.flush()
        os.fsync(self.bio.fileno())


class _FlushingSqlite3(Sqlite3Writer):
    def flush(self) -> None:
        """Commit what was written since the last commit (sqlite syncs the file)."""
        self.conn.commit()


class FlushingWriter(Writer):
    """rosbags ``Writer`` (mcap or sqlite3) with :meth:`flush`."""

    STORAGE_PLUGINS = {StoragePlugin.MCAP: _FlushingMcap, StoragePlugin.SQLITE3: _FlushingSqlite3}

    def flush(self) -> None:
        """Make every message and connection written so far survive a killed process."""
        if self.storage is not None:
            self.storage.flush()
