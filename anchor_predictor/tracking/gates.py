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
  ``node.input_timeout``; none: nothing to compare with, accepted), a vertical
  velocity that changed by more than ``node.max_acceleration * dt + node.speed_noise``
  is refused.
* **After a gap** (the last accepted speed sample older than ``node.input_timeout``) the
  change is bounded by what is physically possible over the gap (:func:`gap_limits`),
  plus ``node.speed_noise``: the downward speed grows at most at the net free-fall
  acceleration from rest in water (submerged weight over the effective mass, no drag);
  it falls at most at the larger of that and the drag's deceleration above the terminal
  speed in water, and at ``node.max_acceleration`` (the bound of the model's
  decelerations) where the tip may be in the soil. A spike after a dropout is refused,
  not believed (issue 19: one -100 m/s after 1 s without samples was accepted).
* **Re-seed**: when ``RESEED_SAMPLES`` consecutive refused speed samples agree with each
  other (each within the speed gate of the one before) but not with the reference, the
  reference was the outlier: it is dropped and the refused samples are taken instead
  (counted as ``speed reseeds`` on /diagnostics, the last one described in ``last
  speed reseed``), so that one believed spike cannot lock out the good samples after
  it.
* **Height gate**: against the last accepted height (same age rule), a range that
  changed by more than ``v * dt + max_acceleration * dt**2 / 2 + node.height_noise`` is
  refused, ``v`` being the fastest the anchor can have been meanwhile as measured: the
  largest ``|vz|`` of the speed samples from ``node.max_skew`` before the last height
  on (and the newest one before that, if fresh), or the speed the last two accepted
  heights imply, whichever is larger (so that a node without an IMU still follows a
  free fall).

A refused sample is counted here (``refused``, shown on /diagnostics), never integrated,
and does not become the reference the next sample is compared with (unless a re-seed
takes it). Both gates forget their references on a reset. Pure (no rclpy).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Callable

from anchor_predictor.physics.anchor.water import WaterColumn
from anchor_predictor.physics.prediction.start import MAX_HEIGHT_M, MAX_SPEED_M_S
from anchor_predictor.physics.schema.parameters import Parameters
from anchor_predictor.stamps import NS_PER_S

from .inputs import HEIGHT, SPEED, InputRejected, Sample
from .settings import Settings

# Raw vertical velocities kept for the height gate: 1 s at 200 Hz.
GATE_SPEED_HISTORY = 200
# Consecutive refused speed samples agreeing with each other that make the reference
# the outlier: two could be a double spike, three at 20-200 Hz is 15-150 ms of a sensor
# consistently saying otherwise.
RESEED_SAMPLES = 3


@dataclass(frozen=True)
class GapLimits:
    """The fastest the downward speed can grow and fall (m/s^2, both >= 0) over a gap."""

    gain: float
    loss: float


@dataclass(frozen=True)
class Reseed:
    """A re-seed of the speed gate: the reference dropped and the samples taken instead."""

    outlier: Sample                  # raw vz (z up) of the dropped reference
    samples: tuple[Sample, ...]      # raw vz of the refused samples taken, oldest first


def gap_limits(params: Parameters, reference_vz: float, may_be_in_soil: bool,
               settings: Settings) -> GapLimits:
    """
    Return the physical limits of the speed's change over a gap (module doc).

    In water du/dt = (W' - c u|u|) / m' (:class:`~anchor_predictor.physics.anchor.
    water.WaterColumn`, W' the submerged weight, m' the effective mass): the gain is at most
    W'/m' (from rest, no drag), the loss at most the larger of W'/m' (a winch holding a
    lowered anchor) and the drag's excess c u^2 / m' - W'/m' at the reference speed u
    (above the terminal speed); ``may_be_in_soil`` adds node.max_acceleration to the loss.
    """
    water = WaterColumn.from_parameters(params)
    gain = water.submerged_weight_n / water.effective_mass_kg
    drag = -float(water.acceleration(max(-reference_vz, 0.0)))
    loss = max(gain, drag)
    if may_be_in_soil:
        loss = max(loss, settings.max_acceleration)
    return GapLimits(gain, loss)


class Gates:
    """The references of both gates and the count of refused samples (module doc)."""

    def __init__(self) -> None:
        self.refused = {HEIGHT: 0, SPEED: 0}
        self.reseeds = 0
        self.last_reseed = ""
        self._heights: deque[Sample] = deque(maxlen=2)       # last two accepted heights
        self._speeds: deque[Sample] = deque(maxlen=GATE_SPEED_HISTORY)  # raw vz (z up)
        self._refused_run: list[Sample] = []   # consecutive refused speeds that agree
        self._reseed: Reseed | None = None     # the last re-seed, until taken

    def clear(self) -> tuple[str, ...]:
        """Forget the references (not the counts); the names of what was held."""
        held = tuple(name for name, ref in (("height gate reference", self._height()),
                                            ("speed gate reference", self._speed()))
                     if ref is not None)
        self._heights.clear()
        self._speeds.clear()
        self._refused_run.clear()
        self._reseed = None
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
        if ref is None or dt is None:   # (dt is None without a reference)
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

        In m/s, either way, from ``ref`` as measured (module doc).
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

    def check_speed(self, stamp_ns: int, vz: float, settings: Settings,
                    after_gap: Callable[[float], GapLimits] | None = None) -> None:
        """
        Refuse an implausible speed (module doc), or re-seed the gate from it.

        Raise InputRejected (speed) for a speed out of the model's domain or a change
        faster than node.max_acceleration allows, or after a gap faster than
        ``after_gap(reference_vz)`` (a :class:`GapLimits`; None: no gate after a gap)
        allows (module doc). A re-seed returns normally: :meth:`take_reseed` says so.
        """
        if -vz > MAX_SPEED_M_S:
            raise InputRejected(SPEED, f"twist.linear.z = {vz!r} m/s: faster than "
                                       f"{MAX_SPEED_M_S:g} m/s downward, the model's "
                                       "limit (ten times any anchor's terminal speed)")
        ref = self._speed()
        if ref is None or stamp_ns < ref.stamp_ns:
            return
        dt = (stamp_ns - ref.stamp_ns) / NS_PER_S
        change = vz - ref.value
        if dt <= settings.input_timeout:
            allowed = settings.max_acceleration * dt + settings.speed_noise
            if abs(change) <= allowed:
                self._refused_run.clear()
                return
            rule = (f"more than node.max_acceleration = {settings.max_acceleration:g} "
                    f"m/s^2 allows (+ node.speed_noise = {settings.speed_noise:g} m/s)")
        elif after_gap is None:
            return
        else:
            limits = after_gap(ref.value)
            # vz is z up: a downward gain is a negative change.
            allowed = (limits.gain if change < 0.0 else limits.loss) * dt \
                + settings.speed_noise
            if abs(change) <= allowed:
                self._refused_run.clear()
                return
            rule = (f"after a gap longer than node.input_timeout, more than the anchor "
                    f"can {'gain' if change < 0.0 else 'lose'} ({allowed:.3g} m/s at "
                    f"{limits.gain if change < 0.0 else limits.loss:.3g} m/s^2 + "
                    "node.speed_noise)")
        if self._reseeded(Sample(stamp_ns, vz), ref, settings):
            return
        self.refused[SPEED] += 1
        raise InputRejected(SPEED, f"twist.linear.z = {vz!r} m/s: changed by "
                                   f"{change:+.3g} m/s in {dt:.3f} s, {rule}: "
                                   "implausible, refused")

    def _reseeded(self, sample: Sample, ref: Sample, settings: Settings) -> bool:
        """
        Count a refused sample in the run of agreeing ones; re-seed at RESEED_SAMPLES.

        True when the run is long enough: the reference ``ref`` is dropped from the
        history and the run's earlier samples put in its place (the caller accepts
        ``sample`` itself).
        """
        run = self._refused_run
        if run:
            dt = (sample.stamp_ns - run[-1].stamp_ns) / NS_PER_S
            agrees = (0.0 <= dt <= settings.input_timeout and abs(sample.value - run[-1].value)
                      <= settings.max_acceleration * dt + settings.speed_noise)
            if not agrees:
                run.clear()
        run.append(sample)
        if len(run) < RESEED_SAMPLES:
            return False
        self._reseed = Reseed(ref, tuple(run))
        self.reseeds += 1
        self.last_reseed = (f"{len(run)} speed samples agreeing with each other "
                            f"(twist.linear.z {run[0].value:g} to {run[-1].value:g} m/s) were "
                            f"refused against twist.linear.z = {ref.value:g} m/s (stamp "
                            f"{ref.stamp_ns}): that reference was the outlier, dropped; "
                            "the gate re-seeded from them")
        if self._speeds and self._speeds[-1] == ref:
            self._speeds.pop()
        self._speeds.extend(run[:-1])
        run.clear()
        return True

    def take_reseed(self) -> Reseed | None:
        """Return the re-seed of the last accepted speed sample, once (None: none)."""
        reseed, self._reseed = self._reseed, None
        return reseed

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
