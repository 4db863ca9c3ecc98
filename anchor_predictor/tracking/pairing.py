# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Pairing a drop height with a speed sample, without flicker.

* the height is paired with the accepted speed sample whose stamp is nearest to its own,
  if the two are at most ``node.max_skew`` apart;
* none accepted yet since the start or a reset: when a speed publisher exists (the ROS
  layer counts them) the height **waits** for its first speed sample as below, like
  every later one (issue 19: the first height handled before the speed sample of the
  same instant was predicted at speed 0 and latched a wrong final depth); when none
  exists (or the caller does not know: the pure default), the anchor is taken to hang
  at rest, speed 0, and the status says so;
* when none is that near but no speed sample at or after the height's stamp has arrived
  yet (the usual case when both sensors stamp the same instant and the height is
  handled first), the height **waits** for one, without a warning: the next speed
  sample re-pairs it; the wait is bounded: once ``node.max_skew`` of node time has
  passed since the height arrived (a sample stamped within the skew after the height is
  due by then, delivered with the same latency) it is "not paired" (WARN);
* when a speed sample at or after the height's stamp exists and none is within the
  skew, it is "not paired" at once.

Pure (no rclpy).
"""

from __future__ import annotations

from bisect import bisect_left
from typing import Sequence

from anchor_predictor.stamps import NS_PER_S

from .inputs import Sample

PAIRED, WAITING, NOT_PAIRED = "paired", "waiting", "not paired"


def not_paired_message(max_skew: float) -> str:
    return (f"drop_height and speed not paired: stamps more than node.max_skew = "
            f"{max_skew:g} s apart")


def _stamp(sample: Sample) -> int:
    return sample.stamp_ns


def nearest_sample(samples: Sequence[Sample], stamp_ns: int) -> Sample:
    """
    Return the sample of ``samples`` (non-empty, in stamp order) nearest to ``stamp_ns``.

    The earliest of equally near ones. By bisection: a linear scan of the speed history
    at every height cost ~0.1 ms of the executor's time at 200 Hz (docs/benchmarks.md).
    """
    after = bisect_left(samples, stamp_ns, key=_stamp)
    if after == 0:
        return samples[0]
    before = samples[bisect_left(samples, samples[after - 1].stamp_ns, key=_stamp)]
    if after == len(samples) or stamp_ns - before.stamp_ns <= samples[after].stamp_ns - stamp_ns:
        return before
    return samples[after]


def pair_speed(height: Sample, speeds: Sequence[Sample], max_skew: float,
               speed_expected: bool = False) -> tuple[Sample | None, str]:
    """
    Pair ``height`` with a speed sample.

    (the speed sample paired or None, PAIRED / WAITING / NOT_PAIRED) for ``height``
    among ``speeds`` (accepted, in stamp order); before any speed (None, WAITING) when
    ``speed_expected`` (a speed publisher exists), else (None, PAIRED): speed 0.
    """
    if not speeds:
        return None, WAITING if speed_expected else PAIRED
    nearest = nearest_sample(speeds, height.stamp_ns)
    if abs(nearest.stamp_ns - height.stamp_ns) / NS_PER_S <= max_skew:
        return nearest, PAIRED
    if speeds[-1].stamp_ns < height.stamp_ns:
        return None, WAITING
    return None, NOT_PAIRED


class PairingWait:
    """The height waiting for its speed sample, and since when (node time)."""

    def __init__(self) -> None:
        self.height: Sample | None = None
        self.since_ns: int | None = None

    def clear(self) -> None:
        self.height = self.since_ns = None

    def wait(self, height: Sample, now_ns: int | None, max_skew: float) -> bool:
        """
        Return True while ``height`` may still wait.

        A new height starts its wait at ``now_ns``; False once the wait is over (then
        cleared).
        """
        if self.height is not height:
            self.height, self.since_ns = height, now_ns or None
        if self.expired(now_ns, max_skew):
            self.clear()
            return False
        return True

    def expired(self, now_ns: int | None, max_skew: float) -> bool:
        """Return True if a wait is pending and more than ``max_skew`` of node time has passed."""
        return (self.height is not None and self.since_ns is not None
                and bool(now_ns and now_ns - self.since_ns > max_skew * NS_PER_S))
