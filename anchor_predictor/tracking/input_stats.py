# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
What came in on each input topic: counts, stamp gaps, the altimeter's own period.

So that an integrator can compare what the node received with what was sent (issue 36
items 2 and 3):

* per topic (``drop_height``, ``speed``, ``soil``) the messages **received** (every one
  handed to the tracker while active), **accepted**, **refused** (with a reason) and
  **ignored** (older than the newest of its kind, or a ``+Inf`` range): received =
  accepted + refused + ignored. Kept over resets, like the other counters;
* per stamped topic the **largest gap** between consecutive stamps received in the
  current drop (s): the hole a stalled node, a stalled sensor or lost messages leave. A
  stamp not newer than the one before (reordering, a time jump) adds no gap. The drop
  starts at the first input, a reset, or a height above the mudline after rest;
* the altimeter's own **period**: the median of the last :data:`PERIOD_INTERVALS`
  intervals between consecutive accepted height stamps of the drop (None before
  :data:`PERIOD_MIN_INTERVALS`). A height older than :func:`late_after` (three periods
  plus ``node.max_skew``) while the altimeter should still echo is late: the status
  says its age (.health), long before ``node.input_timeout``.

Pure; no lock (the tracker's lock guards it, as all of Health).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from statistics import median

from anchor_predictor.stamps import NS_PER_S

from .inputs import HEIGHT, SOIL, SPEED

# Intervals of the altimeter's period estimate (the median is robust to one lost echo).
PERIOD_INTERVALS = 16
PERIOD_MIN_INTERVALS = 3
# A height is late once older than this many periods, plus node.max_skew (jitter margin).
LATE_PERIODS = 3.0
STAMPED = (HEIGHT, SPEED)


def late_after(period_s: float, max_skew: float) -> float:
    """Return the age (s) beyond which the newest height is late for its period."""
    return LATE_PERIODS * period_s + max_skew


@dataclass
class TopicCounts:
    """Messages of one input topic, and its largest stamp gap in the current drop."""

    received: int = 0
    accepted: int = 0
    refused: int = 0
    ignored: int = 0
    last_stamp_ns: int | None = None    # newest stamp received in the drop
    max_gap_ns: int = 0


class InputStats:
    """Counts per input topic and the altimeter's period (see the module doc)."""

    def __init__(self) -> None:
        self.topics = {kind: TopicCounts() for kind in (HEIGHT, SPEED, SOIL)}
        self._height_intervals: deque[int] = deque(maxlen=PERIOD_INTERVALS)
        self._last_height_ns: int | None = None

    def received(self, kind: str, stamp_ns: int | None = None) -> None:
        """Count a message of ``kind`` handed in; its stamp (if a valid one) for the gap."""
        counts = self.topics.get(kind)
        if counts is None:
            return
        counts.received += 1
        if not isinstance(stamp_ns, int) or isinstance(stamp_ns, bool) or stamp_ns <= 0:
            return
        last = counts.last_stamp_ns
        if last is None or stamp_ns > last:
            if last is not None:
                counts.max_gap_ns = max(counts.max_gap_ns, stamp_ns - last)
            counts.last_stamp_ns = stamp_ns

    def accepted(self, kind: str, stamp_ns: int | None = None) -> None:
        counts = self.topics.get(kind)
        if counts is None:
            return
        counts.accepted += 1
        if kind == HEIGHT and stamp_ns is not None:
            last = self._last_height_ns
            if last is not None and stamp_ns > last:
                self._height_intervals.append(stamp_ns - last)
            self._last_height_ns = stamp_ns

    def refused(self, kind: str) -> None:
        if kind in self.topics:
            self.topics[kind].refused += 1

    def ignored(self, kind: str | None) -> None:
        if kind in self.topics:
            self.topics[kind].ignored += 1

    def new_drop(self, kind: str | None = None, stamp_ns: int | None = None) -> None:
        """
        Start the drop's gaps and the altimeter's period over (the counts stay).

        ``kind``'s ``stamp_ns``, the input that starts the drop, is its first stamp.
        """
        for counts in self.topics.values():
            counts.last_stamp_ns = None
            counts.max_gap_ns = 0
        self._height_intervals.clear()
        self._last_height_ns = None
        if kind in self.topics:
            self.topics[kind].last_stamp_ns = stamp_ns
            if kind == HEIGHT:
                self._last_height_ns = stamp_ns

    @property
    def height_period_s(self) -> float | None:
        """Return the altimeter's period (s) in this drop, None until enough heights."""
        if len(self._height_intervals) < PERIOD_MIN_INTERVALS:
            return None
        return median(self._height_intervals) / NS_PER_S

    def values(self) -> tuple[tuple[str, str], ...]:
        """Return the key values: per topic the counts, per stamped topic the gap (s)."""
        out = []
        for kind, c in self.topics.items():
            out += [(f"{kind} received", str(c.received)),
                    (f"{kind} accepted", str(c.accepted)),
                    (f"{kind} refused", str(c.refused)),
                    (f"{kind} ignored", str(c.ignored))]
            if kind in STAMPED:
                out.append((f"{kind} largest stamp gap (s)", f"{c.max_gap_ns / NS_PER_S:.3f}"))
        return tuple(out)
