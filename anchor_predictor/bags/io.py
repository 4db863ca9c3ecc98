"""Reading and writing rosbag2 recordings on the pure-Python ``rosbags`` library.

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
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Iterator, Mapping

from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                QosReliability, QosTime)
from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from anchor_predictor.stamps import NS_PER_S, split_ns

STORAGES = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}
BAG_VERSION = 9  # what rosbag2 on Jazzy writes
_STORAGE_SUFFIXES = (".db3", ".mcap")


class BagError(RuntimeError):
    """A bag that cannot be read or written (the message is one line, for the user)."""


class BagWriteError(BagError):
    """A bag being written that cannot be created, written to or finished (disk full,
    permissions, storage errors): an output not written."""


@functools.lru_cache(maxsize=1)
def typestore():
    """The ROS 2 Jazzy message types of rosbags (built once)."""
    return get_typestore(Stores.ROS2_JAZZY)


def qos(*, reliable: bool = True, transient_local: bool = False, depth: int = 10) -> Qos:
    """A rosbags QoS record for ``offered_qos_profiles`` (keep-last history)."""
    never = QosTime(0, 0)
    return Qos(QosHistory.KEEP_LAST, depth,
               QosReliability.RELIABLE if reliable else QosReliability.BEST_EFFORT,
               QosDurability.TRANSIENT_LOCAL if transient_local else QosDurability.VOLATILE,
               never, never, QosLiveliness.AUTOMATIC, never, False)


@dataclass(frozen=True)
class RawMessage:
    """One recorded message, still serialized.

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
    """A topic of a bag: its type (the first recorded, if several publishers used
    different ones: ``msgtypes`` lists all), message count and recorded QoS profiles."""

    name: str
    msgtype: str
    count: int
    offered_qos: tuple[Qos, ...]
    msgtypes: tuple[str, ...] = ()


class BagReader:
    """An open bag; use as a context manager.

    ``topics`` maps each recorded topic name to its :class:`TopicInfo`; ``storage`` is
    ``sqlite3`` or ``mcap``; ``custom_data`` is the metadata's ``custom_data`` mapping;
    ``start_time`` and ``end_time`` bound the bag time (ns); ``opened_file`` is the
    storage file read directly when the directory has no ``metadata.yaml``.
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
        try:
            self._reader = Reader(target)
            self._reader.open()
        except FileNotFoundError:
            raise BagError(f"{self.path}: no such bag") from None
        except Exception as exc:  # rosbags raises several types for unreadable bags
            hint = ""
            if target.suffix == ".mcap" or any(self.path.glob("*.mcap")):
                hint = "; an mcap file cut off before it was closed can be repaired " \
                       "with `mcap recover`"
            raise BagError(f"{self.path}: cannot open the bag ({_describe(exc)}){hint}") \
                from None
        self.topics: dict[str, TopicInfo] = {}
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
        self.custom_data: Mapping[str, str] = dict(getattr(metadata, "custom", None) or {})
        self.storage = _storage_name(self.path, self._reader)
        self.start_time = self._reader.start_time if self._reader.message_count else 0
        self.end_time = self._reader.end_time if self._reader.message_count else 0
        self.message_count = self._reader.message_count

    def __enter__(self) -> "BagReader":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        if self._reader.is_open:
            self._reader.close()

    def messages(self, topics: Iterable[str] | None = None) -> Iterator[RawMessage]:
        """The messages of ``topics`` (all when None) in bag-time order.

        A storage that breaks off (truncated file, corrupt page or chunk) raises
        BagError naming the last message read.
        """
        wanted = None if topics is None else set(topics)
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


def deserialize(message: RawMessage):
    """The rosbags message object of a :class:`RawMessage`; BagError names it if corrupt."""
    try:
        return typestore().deserialize_cdr(message.data, message.msgtype)
    except Exception as exc:  # a corrupt payload can fail in many ways inside rosbags
        raise BagError(f"{message.where} ({message.msgtype}) cannot be deserialized: "
                       f"{_describe(exc)}") from None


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
    """True for a directory holding only what a rosbag2 writer puts there."""
    if not path.is_dir():
        return False
    entries = list(path.iterdir())
    return bool(entries) and all(
        p.is_file() and (p.name == "metadata.yaml" or p.suffix in _STORAGE_SUFFIXES
                         or p.name.endswith(tuple(s + "-journal" for s in _STORAGE_SUFFIXES)))
        for p in entries)


class BagWriter:
    """Write a new bag; use as a context manager.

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
        self._connections: dict[str, object] = {}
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
        """Write already serialized CDR bytes at bag time ``timestamp`` (ns); raises
        BagWriteError when the storage refuses (disk full, ...)."""
        try:
            self._writer.write(self._connections[topic], int(timestamp), data)
        except Exception as exc:
            raise BagWriteError(f"{self.path}: cannot write {topic} "
                                f"({_describe(exc)})") from None
        self.counts[topic] += 1

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is not None:
            self._discard()
            return
        try:
            self._writer.close()
            self._writer = None
            if self.path.exists():
                self._check_target()  # it may have appeared while we were writing
                shutil.rmtree(self.path)
            (self._tmp / self.path.name).replace(self.path)
        except BagError as exc:   # OUT appeared meanwhile: the output is not written
            self._discard()
            raise BagWriteError(str(exc)) from None
        except Exception as exc:
            self._discard()
            raise BagWriteError(f"{self.path}: cannot finish the bag "
                                f"({_describe(exc)})") from None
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


def time_message(stamp_ns: int):
    """builtin_interfaces/msg/Time of an integer-ns stamp (rosbags type)."""
    sec, nanosec = split_ns(stamp_ns)
    return typestore().types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec)


def header_message(stamp_ns: int, frame_id: str):
    """std_msgs/msg/Header (rosbags type)."""
    return typestore().types["std_msgs/msg/Header"](stamp=time_message(stamp_ns),
                                                    frame_id=frame_id)


# Recorded input topics, as `ros2 bag record` names them (absolute), and their types.
INPUT_TYPES = {"/drop_height": "sensor_msgs/msg/Range",
               "/speed": "geometry_msgs/msg/TwistStamped",
               "/soil": "std_msgs/msg/String"}
# What a sensor driver typically offers: sensor-data QoS for the sensors, reliable soil.
INPUT_QOS = {"/drop_height": qos(reliable=False, depth=5),
             "/speed": qos(reliable=False, depth=5),
             "/soil": qos(reliable=True, depth=10)}


def write_simulated_drop(drop, path: str | Path, *, storage: str = "sqlite3",
                         force: bool = False, latency_ns: tuple[int, int] = (500_000, 2_500_000),
                         seed: int = 0, custom_data: Mapping[str, str] | None = None,
                         height_frame: str = "anchor_altimeter",
                         speed_frame: str = "anchor_imu") -> dict[str, int]:
    """Record a :class:`~anchor_predictor.sim.drop.SimulatedDrop` as a bag.

    Each reading is written as ``ros2 bag record`` would receive it: bag time = the
    reading's stamp plus a transport latency drawn uniformly from ``latency_ns`` (ns),
    in bag-time order, on ``/drop_height`` (Range: the altimeter metadata of
    drop_simulation), ``/speed`` (TwistStamped, ``twist.linear.z``) and ``/soil``
    (String). ``custom_data`` goes into the metadata (label synthetic data there).
    Returns the message count per topic.
    """
    import numpy as np

    from anchor_predictor.sim import drop as ds

    types = typestore().types
    Range, TwistStamped = types["sensor_msgs/msg/Range"], types["geometry_msgs/msg/TwistStamped"]
    Twist, Vector3 = types["geometry_msgs/msg/Twist"], types["geometry_msgs/msg/Vector3"]
    String = types["std_msgs/msg/String"]
    rng = np.random.default_rng(seed)
    rows = []
    for event in drop.events():
        if event.topic == ds.TOPIC_HEIGHT:
            msg = Range(header=header_message(event.stamp_ns, height_frame),
                        radiation_type=ds.ALTIMETER_RADIATION_TYPE,
                        field_of_view=ds.ALTIMETER_FIELD_OF_VIEW,
                        min_range=ds.ALTIMETER_MIN_RANGE, max_range=ds.ALTIMETER_MAX_RANGE,
                        range=event.value, variance=0.0)
        elif event.topic == ds.TOPIC_SPEED:
            msg = TwistStamped(header=header_message(event.stamp_ns, speed_frame),
                               twist=Twist(linear=Vector3(x=0.0, y=0.0, z=event.value),
                                           angular=Vector3(x=0.0, y=0.0, z=0.0)))
        else:
            msg = String(data=event.value)
        received = event.stamp_ns + int(rng.integers(*latency_ns, endpoint=True))
        rows.append((received, "/" + event.topic, msg))
    rows.sort(key=lambda row: row[0])
    with BagWriter(path, storage=storage, force=force, custom_data=custom_data) as writer:
        for topic, msgtype in INPUT_TYPES.items():
            writer.add_topic(topic, msgtype, [INPUT_QOS[topic]])
        for received, topic, msg in rows:
            writer.write(topic, received, msg)
    return dict(writer.counts)


def _point_layout(residue: int, joints: int):
    """Layout of a JointTrajectoryPoint with ``joints`` values in positions, velocities
    and accelerations and an empty effort, starting at ``residue`` (0 or 4) modulo 8:
    byte offsets from its start of the three element counts, of the three arrays of
    doubles, of time_from_start, and its length."""
    p, counts, doubles = 0, [], []
    for _ in range(3):
        counts.append(p)
        p += 4                                  # uint32 element count
        if joints:
            p += (-(residue + p)) % 8           # doubles align to 8
        doubles.append(p)
        p += 8 * joints
    p += 4                                      # effort: empty sequence, count 0
    duration = p
    p += 8                                      # int32 sec, uint32 nanosec
    return counts, doubles, duration, p


def joint_trajectory_cdr(stamp_ns: int, frame_id: str, joint_names: list[str],
                         positions, velocities, accelerations, times_ns) -> bytes:
    """CDR of a trajectory_msgs/msg/JointTrajectory, byte for byte what
    ``serialize(msg, 'trajectory_msgs/msg/JointTrajectory')`` gives, built with numpy.

    Each point has ``positions``, ``velocities`` and ``accelerations`` (arrays of shape
    (points, joints) or (points,) for one joint) and an empty ``effort``;
    ``times_ns`` are the points' ``time_from_start`` in integer ns. A profile of a few
    hundred points costs tens of microseconds this way instead of milliseconds of
    per-point message objects, which is most of an offline replay's time otherwise.
    """
    import struct

    import numpy as np

    arrays = [np.asarray(a, dtype="<f8") for a in (positions, velocities, accelerations)]
    count = arrays[0].shape[0]
    joints = 1 if arrays[0].ndim == 1 else arrays[0].shape[1]
    arrays = [a.reshape(count, joints) for a in arrays]
    times = np.asarray(times_ns, dtype=np.int64)
    body = bytearray()

    def align(n: int) -> None:
        body.extend(b"\0" * ((-len(body)) % n))

    def put_string(text: str) -> None:
        raw = text.encode("utf-8") + b"\0"
        align(4)
        body.extend(struct.pack("<I", len(raw)) + raw)

    sec, nanosec = split_ns(stamp_ns)
    body.extend(struct.pack("<iI", sec, nanosec))
    put_string(frame_id)
    align(4)
    body.extend(struct.pack("<I", len(joint_names)))
    for name in joint_names:
        put_string(name)
    align(4)
    body.extend(struct.pack("<I", count))
    layouts = {r: _point_layout(r, joints) for r in (0, 4)}
    starts = np.empty(count, dtype=np.int64)
    residues = np.empty(count, dtype=np.int64)
    offset = len(body)
    for k in range(count):   # residues settle into a period of 1 or 2 points
        starts[k], residues[k] = offset, offset % 8
        offset += layouts[offset % 8][3]
    words = np.zeros(offset // 4, dtype="<u4")
    words[: len(body) // 4] = np.frombuffer(bytes(body), dtype="<u4")
    for r, (counts, doubles, duration, _) in layouts.items():
        rows = residues == r
        if not rows.any():
            continue
        base = starts[rows] // 4
        for array, at, start in zip(arrays, counts, doubles):
            words[base + at // 4] = joints
            if joints:
                cols = (base + start // 4)[:, None] + np.arange(2 * joints)
                words[cols] = array[rows].view("<u4").reshape(-1, 2 * joints)
        sec_ns, nsec_ns = np.divmod(times[rows], NS_PER_S)   # split_ns, vectorized
        words[base + duration // 4] = sec_ns.astype("<i4").view("<u4")
        words[base + duration // 4 + 1] = nsec_ns.astype("<u4")
    return b"\x00\x01\x00\x00" + words.tobytes()
