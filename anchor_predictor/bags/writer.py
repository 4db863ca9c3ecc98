# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""Writing a new rosbag2 bag (sqlite3 or mcap) with rosbags, atomically."""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path
from typing import Iterable, Mapping, cast

from rosbags.interfaces import Connection, Qos
from rosbags.rosbag2 import Writer

from .reader import (BAG_VERSION, STORAGES, BagError, BagWriteError, _describe,
                     is_bag_directory, serialize, typestore)


class BagWriter:
    """
    Write a new bag; use as a context manager.

    The bag is written beside ``path`` in a temporary folder and moved into place when
    the ``with`` block ends without error, so an interrupted run leaves nothing half
    written and, with ``force``, the old bag survives until the new one is complete.
    An existing ``path`` is refused unless ``force``; even then only a rosbag2 bag
    directory is replaced, never any other file or folder.
    """

    def __init__(self, path: str | Path, *, storage: str = "sqlite3", force: bool = False,
                 custom_data: Mapping[str, str] | None = None):
        if storage not in STORAGES:
            raise BagError(f"storage {storage!r}: must be one of {', '.join(STORAGES)}")
        self.path = Path(path)
        self.storage = storage
        self.force = force
        self.custom_data = dict(custom_data or {})
        self._check_target()
        self._writer: Writer | None = None
        self._tmp: Path | None = None
        self._connections: dict[str, Connection] = {}
        self.counts: dict[str, int] = {}

    def _check_target(self) -> None:
        if not (self.path.exists() or self.path.is_symlink()):
            return
        if not self.force:
            raise BagError(f"{self.path} exists already; pass --force to replace it")
        if not is_bag_directory(self.path):
            raise BagError(f"{self.path} exists and is not a rosbag2 bag directory; "
                           "not replacing it even with --force")

    def __enter__(self) -> "BagWriter":
        parent = self.path.absolute().parent
        try:
            parent.mkdir(parents=True, exist_ok=True)
            self._tmp = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", dir=parent))
            self._writer = Writer(self._tmp / self.path.name, version=BAG_VERSION,
                                  storage_plugin=STORAGES[self.storage])
            for key, value in self.custom_data.items():
                self._writer.set_custom_data(key, value)
            self._writer.open()
        except Exception as exc:
            self._discard()
            raise BagWriteError(f"{self.path}: cannot create the bag "
                                f"({_describe(exc)})") from None
        return self

    def add_topic(self, topic: str, msgtype: str, offered_qos: Iterable[Qos] = ()) -> None:
        """Declare a topic (absolute name, e.g. ``/final_depth``) before writing to it."""
        assert self._writer is not None, "use BagWriter as a context manager"
        self._connections[topic] = self._writer.add_connection(
            topic, msgtype, typestore=typestore(), offered_qos_profiles=list(offered_qos))
        self.counts[topic] = 0

    def write(self, topic: str, timestamp: int, message) -> None:
        """Serialize a rosbags message object and write it at bag time ``timestamp`` (ns)."""
        conn = self._connections[topic]
        self.write_raw(topic, timestamp, serialize(message, conn.msgtype))

    def write_raw(self, topic: str, timestamp: int, data: bytes) -> None:
        """
        Write already serialized CDR bytes at bag time ``timestamp`` (ns).

        Raises BagWriteError when the storage refuses (disk full, ...).
        """
        try:
            # Open inside the with block; outside it None, whose AttributeError is reported.
            cast(Writer, self._writer).write(self._connections[topic], int(timestamp), data)
        except Exception as exc:
            raise BagWriteError(f"{self.path}: cannot write {topic} "
                                f"({_describe(exc)})") from None
        self.counts[topic] += 1

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is not None:
            self._discard()
            return
        try:
            cast(Writer, self._writer).close()   # opened by __enter__
            self._writer = None
            if self.path.exists():
                self._check_target()  # it may have appeared while we were writing
                shutil.rmtree(self.path)
            (cast(Path, self._tmp) / self.path.name).replace(self.path)
        except BagError as error:   # OUT appeared meanwhile: the output is not written
            self._discard()
            raise BagWriteError(str(error)) from None
        except Exception as error:
            self._discard()
            raise BagWriteError(f"{self.path}: cannot finish the bag "
                                f"({_describe(error)})") from None
        self._discard()

    def _discard(self) -> None:
        if self._writer is not None:
            try:
                self._writer.abort()
            except Exception:  # the writer is being thrown away; its state no longer matters
                pass
            self._writer = None
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None
