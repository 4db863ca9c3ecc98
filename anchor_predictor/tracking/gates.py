# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Plausibility gates on the tracker's inputs.

Plausibility gates: measurements the anchor cannot physically produce are refused as
inputs before they reach the state (docs/ros_interface.md, "Input rules", gives the
defaults' reasons).

* **Limits of the model's domain** (no earlier sample needed): a range above
  ``MAX_HEIGHT_M`` (12 km: no seabed is that deep, the deepest ocean is about 11 km) and a
  downward speed above ``MAX_SPEED_M_S`` (500 m/s: more than ten times the terminal speed
  of any torpedo anchor) are refused as inputs, not handed to the model to fail.
* **Speed gate**: against the last accepted speed sample (stamps ``dt`` s apart, at most
  ``node.input_timeout``; older or none: nothing to compare with, accepted), a vertical
  velocity that changed by more than ``node.max_acceleration * dt + node.speed_noise``
  is refused.
* **Height gate**: against the last accepted height (same age rule), a range that
  changed by more than ``v * dt + max_acceleration * dt**2 / 2 + node.height_noise`` is
  refused, ``v`` being the fastest the anchor can have been meanwhile as measured: the
  largest ``|vz|`` of the speed samples from ``node.max_skew`` before the last height
  on (and the newest one before that, if fresh), or the speed the last two accepted
  heights imply, whichever is larger (so that a node without an IMU still follows a
  free fall).

A refused sample is counted here (``refused``, shown on /diagnostics), never integrated,
and does not become the reference the next sample is compared with. Both gates forget
their references on a reset. Pure (no rclpy).
"""

from __future__ import annotations

from collections import deque

from anchor_predictor.physics.prediction import MAX_HEIGHT_M, MAX_SPEED_M_S
from anchor_predictor.stamps import NS_PER_S

from .inputs import HEIGHT, SPEED, InputRejected, Sample
from .settings import Settings

# Raw vertical velocities kept for the height gate: 1 s at 200 Hz.
GATE_SPEED_HISTORY = 200


class Gates:
    """The references of both gates and the count of refused samples (module doc)."""

    def __init__(self):
        self.refused = {HEIGHT: 0, SPEED: 0}
        self._heights: deque[Sample] = deque(maxlen=2)       # last two accepted heights
        self._speeds: deque[Sample] = deque(maxlen=GATE_SPEED_HISTORY)  # raw vz (z up)

    def clear(self) -> tuple[str, ...]:
        """Forget the references (not the counts); the names of what was held."""
        held = tuple(name for name, ref in (("height gate reference", self._height()),
                                            ("speed gate reference", self._speed()))
                     if ref is not None)
        self._heights.clear()
        self._speeds.clear()
        return held

    def _height(self) -> Sample | None:
        return self._heights[-1] if self._heights else None

    def _speed(self) -> Sample | None:
        return self._speeds[-1] if self._speeds else None

    # -- heights -------------------------------------------------------------------

    def check_height(self, stamp_ns: int, value: float, settings: Settings) -> None:
        """
        Refuse an implausible range (module doc).

        Raise InputRejected (drop_height) for a range out of the model's domain or a
        change faster than the speed allows (module doc).
        """
        if value > MAX_HEIGHT_M:
            raise InputRejected(HEIGHT, f"range = {value!r} m: above {MAX_HEIGHT_M:g} m, "
                                        "the model's limit (deeper than any ocean); "
                                        "declare the sensor's span (max_range)")
        ref = self._height()
        dt = _since(ref, stamp_ns, settings)
        if dt is None:
            return
        v = self._speed_bound(ref, stamp_ns, settings)
        allowed = v * dt + 0.5 * settings.max_acceleration * dt * dt + settings.height_noise
        change = value - ref.value
        if abs(change) > allowed:
            self.refused[HEIGHT] += 1
            raise InputRejected(HEIGHT, f"range = {value!r} m: changed by {change:+.3g} m "
                                        f"in {dt:.3f} s, more than the speed allows "
                                        f"({allowed:.3g} m at up to {v:.3g} m/s, "
                                        "node.max_acceleration, node.height_noise): "
                                        "implausible, refused")

    def accept_height(self, stamp_ns: int, value: float) -> None:
        self._heights.append(Sample(stamp_ns, value))

    def _speed_bound(self, ref: Sample, stamp_ns: int, settings: Settings) -> float:
        """
        Return the fastest the tip can have moved since the height ``ref``.

        The fastest (m/s, either way) the tip can have moved since the height ``ref``
        as measured (module doc).
        """
        start = ref.stamp_ns - round(settings.max_skew * NS_PER_S)
        oldest_ns = stamp_ns - round(settings.input_timeout * NS_PER_S)
        v = 0.0
        for sample in reversed(self._speeds):
            if sample.stamp_ns < oldest_ns:
                break
            v = max(v, abs(sample.value))
            if sample.stamp_ns < start:
                break                   # the newest one before the window counts too
        if len(self._heights) == 2:
            before = self._heights[0]
            dt = (ref.stamp_ns - before.stamp_ns) / NS_PER_S
            if 0.0 < dt <= settings.input_timeout:
                v = max(v, abs(ref.value - before.value) / dt)
        return v

    # -- speeds --------------------------------------------------------------------

    def check_speed(self, stamp_ns: int, vz: float, settings: Settings) -> None:
        """
        Refuse an implausible speed (module doc).

        Raise InputRejected (speed) for a speed out of the model's domain or a change
        faster than node.max_acceleration allows (module doc).
        """
        if -vz > MAX_SPEED_M_S:
            raise InputRejected(SPEED, f"twist.linear.z = {vz!r} m/s: faster than "
                                       f"{MAX_SPEED_M_S:g} m/s downward, the model's "
                                       "limit (ten times any anchor's terminal speed)")
        ref = self._speed()
        dt = _since(ref, stamp_ns, settings)
        if dt is None:
            return
        allowed = settings.max_acceleration * dt + settings.speed_noise
        change = vz - ref.value
        if abs(change) > allowed:
            self.refused[SPEED] += 1
            raise InputRejected(SPEED, f"twist.linear.z = {vz!r} m/s: changed by "
                                       f"{change:+.3g} m/s in {dt:.3f} s, more than "
                                       f"node.max_acceleration = "
                                       f"{settings.max_acceleration:g} m/s^2 allows "
                                       f"(+ node.speed_noise = {settings.speed_noise:g} "
                                       "m/s): implausible, refused")

    def accept_speed(self, stamp_ns: int, vz: float) -> None:
        self._speeds.append(Sample(stamp_ns, vz))


def _since(ref: Sample | None, stamp_ns: int, settings: Settings) -> float | None:
    """
    Return the seconds from the sample ``ref`` to ``stamp_ns``.

    None when there is no reference, or it is newer or older than node.input_timeout:
    then there is nothing to compare a new sample with.
    """
    if ref is None:
        return None
    dt = (stamp_ns - ref.stamp_ns) / NS_PER_S
    return dt if 0.0 <= dt <= settings.input_timeout else None
