# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Dead reckoning of the tip depth below the mudline.

Below the mudline the altimeter has no echo; the IMU goes on. The rules:

* from the newest accepted height H (stamp t_H) the tip depth is d = -H + the integral
  of the downward speed u from t_H, by the trapezoidal rule over the stamps of the
  accepted speed samples newer than t_H (older ones were the pairing's and do not
  count); the speed at t_H itself is interpolated linearly between the newest sample at
  or before t_H and the first one after it (none before: the first one after);
* when no height newer than the newest speed sample has arrived and d > 0, the state
  predicted from is the soil state ``predict(params, tip_depth=d, speed=u)``, stamped
  with that speed sample's stamp, u being the sample's own speed; while d <= 0 the
  pairing rule above applies as before;
* a new height restarts the dead reckoning from it (re-integrating the kept speed
  samples newer than it); a reset forgets it; a gap between two integrated instants
  (t_H included) longer than ``node.input_timeout`` stops it until the next height;
* rule Z: a range of exactly 0 means "at or below the mudline" (an altimeter that
  saturates at the seabed), never where below it. It is the height 0 (a mudline state,
  from which the dead reckoning takes over once the integral is positive) only while
  the drop has no height yet (start, reset) or its height is itself a 0 that no speed
  sample has been integrated from. Otherwise it is accepted but changes neither the
  dead reckoning nor the state: while the dead reckoning runs, the integral from the
  last height knows the depth, and a restart at 0 would lose what was gained since the
  impact; once a gap stopped it (or before it started from a positive height), the
  depth below the mudline is unknown and a 0 cannot tell it, so the last prediction is
  kept (WARN, :func:`zero_held_message`) until a height above the mudline (a new drop)
  or a reset;
* the integral accumulates the IMU's velocity error (noise and drift, see
  ``drop_simulation``): the error b it has at the last height gives b * T after T s,
  a random walk of intensity q from there on about q * T**1.5 / sqrt(3) (1 sigma), and
  at rest the heave rule rectifies the noise (about 0.4 sigma_u m per s): the longer
  the horizon from the last height, the less the depth is worth.
"""

from __future__ import annotations

from typing import Sequence

from anchor_predictor.stamps import NS_PER_S

from .inputs import Sample
from .status import ZERO_RANGE_HELD


def zero_held_message(gap_s: float | None) -> str:
    """
    Return the WARN of rule Z: ranges 0 arrive but cannot give the depth (module doc).

    ``gap_s``: the speed gap that stopped the dead reckoning (None: the last height is
    older than node.input_timeout and no dead reckoning from it runs).
    """
    why = ("no fresh drop_height above the mudline (older than node.input_timeout)"
           if gap_s is None else
           f"dead reckoning stopped (speed gap of {gap_s:.3f} s > node.input_timeout)")
    return why + f" and {ZERO_RANGE_HELD}"


def _dr_increment(height: Sample, last: Sample | None, before: Sample | None,
                  sample: Sample) -> tuple[float, float]:
    """
    Return the depth gained and the gap up to ``sample`` (trapezoidal rule).

    Depth in m, gap in s. The step starts at ``last`` (the last integrated sample), or
    for the first sample after the height at the height's instant, the speed there
    interpolated from ``before`` (the newest sample at or before it; None: ``sample``'s
    own).
    """
    if last is not None:
        t0, u0 = last.stamp_ns, last.value
    else:
        t0, u0 = height.stamp_ns, sample.value
        if before is not None:
            w = (height.stamp_ns - before.stamp_ns) / (sample.stamp_ns - before.stamp_ns)
            u0 = before.value + w * (sample.value - before.value)
    gap = (sample.stamp_ns - t0) / NS_PER_S
    return 0.5 * (u0 + sample.value) * gap, gap


def dead_reckon(height: Sample, speeds: Sequence[Sample],
                gap_limit_s: float) -> tuple[list[tuple[int, float, float]], bool]:
    """
    Dead-reckon the tip depth from ``height`` over ``speeds`` (pure function).

    The tracker's rule (module doc); ``speeds`` are accepted samples in stamp order,
    downward speeds after the heave rule. Returns ([(stamp ns, tip depth m, speed m/s)
    at each sample newer than the height], stopped by a gap longer than ``gap_limit_s``).
    """
    points: list[tuple[int, float, float]] = []
    depth, last, before = -height.value, None, None
    for sample in speeds:
        if sample.stamp_ns <= height.stamp_ns:
            before = sample
            continue
        increment, gap = _dr_increment(height, last, before, sample)
        if gap > gap_limit_s:
            return points, True
        depth += increment
        last = sample
        points.append((sample.stamp_ns, depth, sample.value))
    return points, False


class DeadReckoning:
    """
    The dead reckoning from one height over the speed samples after it.

    ``depth`` (m) at the last integrated sample ``sample`` (None: none after the height
    yet); ``stopped`` says why it stopped (a gap of ``gap_s`` s), until the next height.
    """

    def __init__(self) -> None:
        self.height: Sample | None = None
        self.depth = 0.0
        self.sample: Sample | None = None
        self.stopped = ""
        self.gap_s: float | None = None

    @property
    def running(self) -> bool:
        """From a height, over at least one later speed sample, not stopped by a gap."""
        return self.height is not None and self.sample is not None and not self.stopped

    @property
    def in_soil(self) -> bool:
        """Return True while running, with the tip below the mudline."""
        return self.running and self.depth > 0.0

    def restart(self, height: Sample | None, speeds: Sequence[Sample],
                gap_limit_s: float) -> None:
        """Start again from ``height`` (None: forgotten) over the kept ``speeds`` newer than it."""
        self.height = height
        self.depth = 0.0 if height is None else -height.value
        self.sample = None
        self.stopped = ""
        self.gap_s = None
        if height is None:
            return
        for i, sample in enumerate(speeds):
            if sample.stamp_ns > height.stamp_ns:
                self.advance(speeds, i, gap_limit_s)

    def advance(self, speeds: Sequence[Sample], i: int, gap_limit_s: float) -> None:
        """
        Integrate up to ``speeds[i]`` (trapezoidal rule).

        A gap longer than ``gap_limit_s`` stops it.
        """
        height, sample = self.height, speeds[i]
        if height is None or self.stopped or sample.stamp_ns <= height.stamp_ns:
            return
        # The first sample after the height: the speed at the height's instant is
        # interpolated from the newest sample at or before it (if any).
        before = (speeds[i - 1] if i > 0 and speeds[i - 1].stamp_ns <= height.stamp_ns
                  else None)
        increment, gap = _dr_increment(height, self.sample, before, sample)
        if gap > gap_limit_s:
            self.gap_s = gap
            self.stopped = (f"no fresh drop_height and dead reckoning stopped (speed "
                            f"gap of {gap:.3f} s > node.input_timeout): last "
                            "prediction kept")
            return
        self.depth += increment
        self.sample = sample
