# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Reading and writing rosbag2 recordings on the pure-Python ``rosbags`` library.

No rclpy and no rosbag2 are needed: ``anchor-replay`` runs where ``ros2 bag`` is absent.
Bags are rosbag2 directories (``metadata.yaml`` plus storage files) in ``sqlite3`` or
``mcap`` storage, as ``ros2 bag record`` writes them on Jazzy (metadata version 9); a
lone ``.db3`` or ``.mcap`` file is read too.

Every failure surfaces as :class:`BagError` with a one-line message that names the bag
and, where it applies, the topic and the message's index on that topic (0-based, in bag
order), so a command-line tool can print it instead of a traceback.

Messages are serialized with the rosbags typestore (``Stores.ROS2_JAZZY``): its CDR is
what ``rosbags`` and ``rosbag2`` read back exactly, and ``rclpy.serialization`` reads
it too.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Final, Iterable, Iterator, Mapping, cast

import yaml
from mcap.exceptions import McapError
from rosbags.interfaces import Connection, Qos
from rosbags.rosbag2 import Reader, StoragePlugin
from rosbags.rosbag2.metadata import parse_qos
from rosbags.typesys import Stores, get_typestore

from .mcap_stream import StreamContents, read_stream

STORAGES = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}
BAG_VERSION: Final = 9  # what rosbag2 on Jazzy writes
_STORAGE_SUFFIXES = (".db3", ".mcap")


class BagError(RuntimeError):
    """A bag that cannot be read or written (the message is one line, for the user)."""


class BagWriteError(BagError):
    """
    A bag being written that cannot be created, written to or finished.

    Disk full, permissions, storage errors: an output not written.
    """


class MessageError(BagError):
    """
    One recorded message that cannot be used: ``where`` names it, ``reason`` says why.

    The message is ``where: reason``; a caller that lists messages by ``where`` prints
    the ``reason`` after it (and so names the message once).
    """

    def __init__(self, where: str, reason: str):
        super().__init__(f"{where}: {reason}")
        self.where, self.reason = where, reason


@functools.lru_cache(maxsize=1)
def typestore():
    """Return the ROS 2 Jazzy message types of rosbags (built once)."""
    return get_typestore(Stores.ROS2_JAZZY)


@dataclass(frozen=True)
class RawMessage:
    """
    One recorded message, still serialized.

    ``timestamp`` is the bag time (ns, the recorder's receive time); ``index`` counts the
    messages of this topic before it, in bag order.
    """

    topic: str
    msgtype: str
    timestamp: int
    index: int
    data: bytes

    @property
    def where(self) -> str:
        """``/speed message #12``: how errors and warnings name it."""
        return f"{self.topic} message #{self.index}"


@dataclass(frozen=True)
class TopicInfo:
    """
    A topic of a bag: its type, message count and recorded QoS profiles.

    The type is the first recorded one if several publishers used different ones
    (``msgtypes`` lists all).
    """

    name: str
    msgtype: str
    count: int
    offered_qos: tuple[Qos, ...]
    msgtypes: tuple[str, ...] = ()


class BagReader:
    """
    An open bag; use as a context manager.

    ``topics`` maps each recorded topic name to its :class:`TopicInfo`; ``storage`` is
    ``sqlite3`` or ``mcap``; ``custom_data`` is the metadata's ``custom_data`` mapping;
    ``start_time`` and ``end_time`` bound the bag time (ns); ``opened_file`` is the
    storage file read directly when the directory has no ``metadata.yaml``;
    ``recovered`` says that an mcap file without its summary was read as a stream, and
    up to where (None otherwise).
    """

    def __init__(self, path: str | Path):
        self.path = Path(path)
        # A recorder killed before it closed the bag leaves no metadata.yaml: the one
        # storage file still holds the messages (and, for sqlite3, all the index).
        self.opened_file: Path | None = None
        target = self.path
        if self.path.is_dir() and not (self.path / "metadata.yaml").exists():
            files = sorted(p for p in self.path.iterdir() if p.suffix in _STORAGE_SUFFIXES)
            if len(files) != 1:
                found = f"{len(files)} storage files" if files else "no storage file"
                raise BagError(f"{self.path}: not a rosbag2 bag (metadata.yaml is missing "
                               f"and there is {found}; `ros2 bag reindex` can rebuild it)")
            target = self.opened_file = files[0]
        # A cut-off mcap file (no summary), read front to back: what it holds, and where
        # it stopped (``recovered`` says so; ``messages`` ends there with a BagError).
        self._stream: StreamContents | None = None
        self.recovered: str | None = None
        self.topics: dict[str, TopicInfo] = {}
        self.connections: list[Connection] = []
        self.custom_data: Mapping[str, str] = {}
        try:
            self._reader = Reader(target)
            self._reader.open()
        except FileNotFoundError:
            raise BagError(f"{self.path}: no such bag") from None
        except Exception as exc:  # rosbags raises several types for unreadable bags
            self._open_stream(target, exc)
            return
        self._take_connections()

    def _open_stream(self, target: Path, exc: Exception) -> None:
        """Open the bag's mcap file as a stream if rosbags cannot; else say what to do."""
        failed = f"{self.path}: cannot open the bag ({_describe(exc)})"
        storage = [target] if target.is_file() else sorted(
            p for p in target.iterdir() if p.suffix in _STORAGE_SUFFIXES)
        if target.is_dir() and not _metadata_readable(target / "metadata.yaml"):
            # The storage may be whole: read without the metadata (the no-metadata path).
            hint = (f"; move metadata.yaml aside and {storage[0].name} is read directly"
                    if len(storage) == 1 else "")
            raise BagError(f"{failed}: metadata.yaml is not a rosbag2 metadata file{hint}")
        if len(storage) != 1 or storage[0].suffix != ".mcap":
            raise BagError(failed)
        try:
            contents = read_stream(storage[0])
        except (OSError, McapError) as stream_exc:
            raise BagError(f"{failed}; read as a stream: {_describe(stream_exc)}") from None
        if not contents.channels:
            raise BagError(f"{failed}; read as a stream, {storage[0].name} holds no whole "
                           f"channel record ({contents.stopped})")
        self._stream = contents
        # A cut in the summary (or in the metadata record before it) loses no message:
        # the data end record says so, or the count metadata.yaml gives.
        if target.is_dir() and _metadata_count(target / "metadata.yaml") == \
                len(contents.messages):
            contents.data_complete = True
        read = ("every message (the cut is after them)" if contents.data_complete
                else f"{len(contents.messages)} messages, up to the cut")
        self.recovered = (f"{storage[0].name} has no summary: read as a stream, {read}; "
                          f"{contents.stopped}")
        self.topics = {}
        self.connections = []
        for channel in contents.channels.values():
            schema = contents.schemas.get(channel.schema_id)
            msgtype = schema.name if schema is not None else ""
            count = sum(1 for c, _, _ in contents.messages if c == channel.id)
            qos = tuple(_channel_qos(channel))
            known = self.topics.get(channel.topic)
            if known is None:
                self.topics[channel.topic] = TopicInfo(channel.topic, msgtype, count, qos,
                                                       (msgtype,))
            else:
                types = known.msgtypes + (() if msgtype in known.msgtypes else (msgtype,))
                self.topics[channel.topic] = TopicInfo(
                    channel.topic, known.msgtype, known.count + count,
                    known.offered_qos + (qos if msgtype == known.msgtype else ()), types)
        self.custom_data = {}
        self.storage = "mcap"
        stamps = [t for _, t, _ in contents.messages]
        self.start_time = min(stamps) if stamps else 0
        self.end_time = max(stamps) if stamps else 0
        self.message_count = len(stamps)

    def _take_connections(self) -> None:
        self.topics = {}
        for conn in self._reader.connections:
            qos_profiles = tuple(getattr(conn.ext, "offered_qos_profiles", ()) or ())
            known = self.topics.get(conn.topic)
            if known is None:
                self.topics[conn.topic] = TopicInfo(conn.topic, conn.msgtype, conn.msgcount,
                                                    qos_profiles, (conn.msgtype,))
                continue
            types = known.msgtypes + (() if conn.msgtype in known.msgtypes
                                      else (conn.msgtype,))
            if conn.msgtype == known.msgtype:
                qos_profiles = known.offered_qos + qos_profiles
            else:
                qos_profiles = known.offered_qos
            self.topics[conn.topic] = TopicInfo(conn.topic, known.msgtype,
                                                known.count + conn.msgcount, qos_profiles,
                                                types)
        self.connections = list(self._reader.connections)
        metadata = getattr(self._reader.storage, "metadata", None)
        self.custom_data = dict(getattr(metadata, "custom", None) or {})
        self.storage = _storage_name(self.path, self._reader)
        self.start_time = self._reader.start_time if self._reader.message_count else 0
        self.end_time = self._reader.end_time if self._reader.message_count else 0
        self.message_count = self._reader.message_count

    def __enter__(self) -> "BagReader":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        if self._stream is None and self._reader.is_open:
            self._reader.close()

    def messages(self, topics: Iterable[str] | None = None) -> Iterator[RawMessage]:
        """
        Return the messages of ``topics`` (all when None) in bag-time order.

        A storage that breaks off (truncated file, corrupt page or chunk) raises
        BagError naming the last message read.
        """
        wanted = None if topics is None else set(topics)
        if self._stream is not None:
            yield from self._stream_messages(wanted)
            return
        conns = [c for c in self.connections if wanted is None or c.topic in wanted]
        if not conns:
            return
        counts: dict[str, int] = {}
        last: RawMessage | None = None
        stream = self._reader.messages(connections=conns)
        while True:
            try:
                item = next(stream)
            except StopIteration:
                return
            except Exception as exc:  # any storage-level failure ends the stream
                after = f"after {last.where} (bag time {last.timestamp} ns)" if last \
                    else "before its first message"
                raise BagError(f"{self.path}: the bag is truncated or corrupt {after}: "
                               f"{_describe(exc)}") from None
            conn, timestamp, data = item
            index = counts.get(conn.topic, 0)
            counts[conn.topic] = index + 1
            last = RawMessage(conn.topic, conn.msgtype, timestamp, index, bytes(data))
            yield last

    def _stream_messages(self, wanted: set[str] | None) -> Iterator[RawMessage]:
        """Yield the messages read as a stream, in bag-time order; then say where it stopped."""
        contents = cast(StreamContents, self._stream)
        channels = {i: c for i, c in contents.channels.items()
                    if wanted is None or c.topic in wanted}
        if not channels:
            return
        counts: dict[str, int] = {}
        last: RawMessage | None = None
        # Stable: messages of one stamp keep their file order, as rosbags keeps them.
        for channel_id, timestamp, data in sorted(
                (m for m in contents.messages if m[0] in channels), key=lambda m: m[1]):
            channel = channels[channel_id]
            index = counts.get(channel.topic, 0)
            counts[channel.topic] = index + 1
            last = RawMessage(channel.topic, self.topics[channel.topic].msgtype, timestamp,
                              index, data)
            yield last
        if contents.data_complete:
            return
        after = f"after {last.where} (bag time {last.timestamp} ns)" if last \
            else "before its first message"
        raise BagError(f"{self.path}: the bag is truncated or corrupt {after}: read as a "
                       f"stream, {contents.stopped}")


def _metadata_readable(path: Path) -> bool:
    """Return True if ``path`` is missing or a YAML mapping with the rosbag2 key."""
    if not path.exists():
        return True
    try:
        document = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, yaml.YAMLError):
        return False
    return isinstance(document, dict) and "rosbag2_bagfile_information" in document


def _metadata_count(path: Path) -> int | None:
    """Return the message count a readable metadata.yaml gives (None if none)."""
    try:
        document = yaml.safe_load(path.read_text(encoding="utf-8"))
        count = document["rosbag2_bagfile_information"]["message_count"]
    except (OSError, UnicodeDecodeError, yaml.YAMLError, KeyError, TypeError):
        return None
    return count if isinstance(count, int) else None


def _channel_qos(channel) -> list[Qos]:
    """Return the QoS profiles a rosbag2 mcap channel records (none if unreadable)."""
    try:
        return parse_qos(channel.metadata.get("offered_qos_profiles", ""))
    except Exception:  # rosbags' parser: an unreadable profile is no profile
        return []


def deserialize(message: RawMessage):
    """Return the rosbags message object of a :class:`RawMessage`; MessageError if corrupt."""
    try:
        return typestore().deserialize_cdr(message.data, message.msgtype)
    except Exception as exc:  # a corrupt payload can fail in many ways inside rosbags
        raise MessageError(message.where, f"cannot be deserialized as {message.msgtype} "
                           f"({_describe(exc)})") from None


def serialize(message, msgtype: str) -> bytes:
    """CDR bytes of a rosbags message object (what a bag stores)."""
    return bytes(typestore().serialize_cdr(message, msgtype))


def _describe(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0]}" if text else type(exc).__name__


def _storage_name(path: Path, reader: Reader) -> str:
    if path.suffix == ".mcap":
        return "mcap"
    if path.suffix == ".db3":
        return "sqlite3"
    files = {p.suffix for p in path.iterdir()} if path.is_dir() else set()
    return "mcap" if ".mcap" in files else "sqlite3"


def is_bag_directory(path: Path) -> bool:
    """Return True for a directory holding only what a rosbag2 writer puts there."""
    if not path.is_dir():
        return False
    entries = list(path.iterdir())
    return bool(entries) and all(
        p.is_file() and (p.name == "metadata.yaml" or p.suffix in _STORAGE_SUFFIXES
                         or p.name.endswith(tuple(s + "-journal" for s in _STORAGE_SUFFIXES)))
        for p in entries)
