# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
An mcap file read front to back as a stream: what a cut-off recording still holds.

rosbags opens an mcap file from its summary at the end, so a file cut off before the
recorder closed it (no footer) cannot be opened at all. The records before the cut are
whole, though: :func:`read_stream` walks them from the start with the ``mcap`` library's
record types, takes the schemas, channels and messages, and goes on inside a chunk cut
in two (uncompressed, as ``ros2 bag record`` writes them by default) up to its last
whole record. It says where it stopped, in bytes of the file.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path

from mcap.data_stream import ReadDataStream
from mcap.exceptions import McapError
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, Message, Schema
from mcap.stream_reader import MAGIC_SIZE, breakup_chunk

MAGIC = b"\x89MCAP0\r\n"
_RECORD_HEAD = 9        # opcode (1 byte) and length (8)
_CHUNK_HEAD = 8 + 8 + 8 + 4     # start, end, uncompressed size, uncompressed CRC


@dataclass
class StreamContents:
    """
    The whole records of an mcap file, in file order.

    ``messages`` are (channel id, log time ns, data); ``stopped`` is None if the file
    ended with its footer, else where and why the reading stopped (one phrase);
    ``data_complete``: the data section's end record was read, so every message was (a
    file cut off in its summary).
    """

    size: int
    data_complete: bool = False
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[tuple[int, int, bytes]] = field(default_factory=list)
    stopped: str | None = None


def read_stream(path: Path) -> StreamContents:
    """Return what ``path`` holds up to its first incomplete or unreadable record."""
    data = path.read_bytes()
    out = StreamContents(len(data))
    if data[:MAGIC_SIZE] != MAGIC:
        raise McapError("not an mcap file (no mcap magic at its start)")
    offset = _walk(data, MAGIC_SIZE, out, top=True)
    if out.stopped is None and offset < len(data):
        out.stopped = f"unreadable data at byte {offset}"
    return out


def _walk(data: bytes, offset: int, out: StreamContents, top: bool) -> int:
    """Take the records from ``offset`` on; return the offset after the last whole one."""
    end = len(data)
    while offset < end:
        if offset + _RECORD_HEAD > end:
            break
        opcode = data[offset]
        (length,) = struct.unpack_from("<Q", data, offset + 1)
        body_start = offset + _RECORD_HEAD
        if body_start + length > end:
            if top and opcode == Opcode.CHUNK:
                _partial_chunk(data[body_start:], out, body_start)
            if top and out.stopped is None:
                out.stopped = (f"the file is cut off at byte {end} (a record from byte "
                               f"{offset} would end at {body_start + length})")
            return offset
        body = data[body_start:body_start + length]
        if opcode == Opcode.FOOTER and top:
            return end      # the footer's magic follows: the file is whole
        if opcode == Opcode.DATA_END and top:
            out.data_complete = True
        try:
            _take(opcode, body, out)
        except (McapError, struct.error, ValueError, EOFError) as exc:
            if top:
                out.stopped = f"unreadable record at byte {offset} ({exc or type(exc).__name__})"
            return offset
        offset = body_start + length
    if top and out.stopped is None:
        out.stopped = f"the file is cut off at byte {end} (no footer)"
    return offset


def _take(opcode: int, body: bytes, out: StreamContents) -> None:
    stream = ReadDataStream(BytesIO(body))
    if opcode == Opcode.SCHEMA:
        schema = Schema.read(stream)
        out.schemas[schema.id] = schema
    elif opcode == Opcode.CHANNEL:
        channel = Channel.read(stream)
        out.channels[channel.id] = channel
    elif opcode == Opcode.MESSAGE:
        message = Message.read(stream, len(body))
        out.messages.append((message.channel_id, message.log_time, bytes(message.data)))
    elif opcode == Opcode.CHUNK:
        for record in breakup_chunk(Chunk.read(stream)):
            if isinstance(record, Schema):
                out.schemas[record.id] = record
            elif isinstance(record, Channel):
                out.channels[record.id] = record
            elif isinstance(record, Message):
                out.messages.append((record.channel_id, record.log_time, bytes(record.data)))


def _partial_chunk(body: bytes, out: StreamContents, at: int) -> None:
    """Take the whole records of a chunk cut off inside (uncompressed chunks only)."""
    if len(body) < _CHUNK_HEAD + 4:
        return
    (name_length,) = struct.unpack_from("<I", body, _CHUNK_HEAD)
    records = _CHUNK_HEAD + 4 + name_length + 8
    if len(body) < records:
        return
    compression = body[_CHUNK_HEAD + 4:_CHUNK_HEAD + 4 + name_length].decode(errors="replace")
    if compression:
        out.stopped = (f"the file is cut off inside a {compression}-compressed chunk at "
                       f"byte {at}, which cannot be read in part")
        return
    _walk(body[records:], 0, out, top=False)
