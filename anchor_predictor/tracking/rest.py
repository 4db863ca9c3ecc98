# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Rest detection after the penetration.

Once the anchor has stopped in the soil, the final state is held, so that the IMU's
noise (rectified by the heave rule, and its drift) no longer moves the final depth.

* the anchor is **at rest** when the dead reckoning runs with the tip below the mudline
  and every accepted speed sample over at least ``node.rest_time`` s (stamps) has
  ``|vz| <= node.speed_noise``; a sample outside the band, or the tip not in the soil,
  starts the wait again;
* at rest the state predicted from is held: the dead-reckoned soil state (depth, speed,
  stamp) at the sample that completed the wait. Later speed samples change nothing (the
  final depth stops moving); a parameter or soil change re-runs the prediction from the
  held state;
* a new drop (a height above the mudline accepted, i.e. the dead reckoning restarts) or
  a reset (``Tracker.reset``, a time jump) starts over.

Pure (no rclpy).
"""

from __future__ import annotations

from anchor_predictor.stamps import NS_PER_S

from .inputs import Sample
from .settings import Settings


class RestDetector:
    """The wait for rest and, at rest, the held state (module doc)."""

    def __init__(self) -> None:
        self.quiet_since_ns: int | None = None  # first sample of the current quiet run
        self.sample: Sample | None = None       # held: the speed sample at rest
        self.depth = 0.0                        # held: the dead-reckoned tip depth (m)
        self.rests = 0                          # times the anchor came to rest

    @property
    def at_rest(self) -> bool:
        return self.sample is not None

    def clear(self) -> tuple[str, ...]:
        """Start over; the names of what was held."""
        held = ("rest state",) if self.at_rest else ()
        if self.quiet_since_ns is not None and not held:
            held = ("rest wait",)
        self.quiet_since_ns = None
        self.sample = None
        self.depth = 0.0
        return held

    def update(self, stamp_ns: int, vz: float, in_soil: bool, sample: Sample | None,
               depth: float, settings: Settings) -> bool:
        """
        Take one accepted speed sample; return True if the anchor has just come to rest.

        ``vz`` is the raw speed (m/s, z up), taken after the dead reckoning advanced to
        ``sample``/``depth``.
        """
        if self.at_rest:
            return False
        if not in_soil or abs(vz) > settings.speed_noise:
            self.quiet_since_ns = None
            return False
        if self.quiet_since_ns is None:
            self.quiet_since_ns = stamp_ns
        if (stamp_ns - self.quiet_since_ns) / NS_PER_S < settings.rest_time:
            return False
        self.sample, self.depth = sample, depth
        self.rests += 1
        return True
