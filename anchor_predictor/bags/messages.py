"""Messages built for bags: headers, stamps and the profile's JointTrajectory as CDR."""

from __future__ import annotations

import struct

import numpy as np

from anchor_predictor.stamps import NS_PER_S, split_ns

from .reader import typestore


def time_message(stamp_ns: int):
    """builtin_interfaces/msg/Time of an integer-ns stamp (rosbags type)."""
    sec, nanosec = split_ns(stamp_ns)
    return typestore().types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec)


def header_message(stamp_ns: int, frame_id: str):
    """std_msgs/msg/Header (rosbags type)."""
    return typestore().types["std_msgs/msg/Header"](stamp=time_message(stamp_ns),
                                                    frame_id=frame_id)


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
