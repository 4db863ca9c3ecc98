# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Measured state in, prediction requests out: the pure core of the ROS node.

No rclpy here. The node (``anchor_predictor.ros.node``) and the bag replay feed the same
:class:`Tracker` with plain values: stamps in integer nanoseconds (ROS or bag time),
heights and speeds as floats, soil updates as text. The tracker validates every input,
pairs height with speed, notices backward time jumps, keeps the one newest prediction
request (counting the ones it supersedes) and reports health.

The rules, each in the module that applies it (and in docs/ros_interface.md, "Input
rules"): pairing a height with a speed, or speed 0 for a hanging anchor without a speed
publisher (:mod:`.pairing`); stamps, the node clock and time jumps (:mod:`.timing`);
plausibility gates (:mod:`.gates`); altimeter readings, REP 117 (:mod:`.altimeter`);
dead reckoning below the mudline (:mod:`.dead_reckoning`); rest after the penetration
(:mod:`.rest`). A request is stamped with the newest measurement it uses.

Heights are of the anchor tip above the mudline (m, >= 0). Vertical velocity is z up
(REP 103), so a falling anchor has negative ``vz``; the model's speed is downward,
``u = -vz``. Upward velocity up to ``node.upward_speed_tolerance`` (heave of a hanging
anchor) is taken as u = 0; beyond it the sample is refused.

The parts, each usable alone: :class:`~.measured.Measured` (the measured state and the
choice of the state to predict from), :class:`~.latest_slot.LatestSlot` (the one pending
request), :class:`~.health.Health` (counters, problems, the status) and
:mod:`.parameter_updates` (checking a change, stateless).

Lock rules (the only place they are written):

1. One lock, ``Tracker._lock``, guards the measured state, the parameters and settings,
   the health and the key of the last request. Every public method takes it once and
   releases it before returning; methods ending in ``_locked`` run with it held and
   never take it. Measured and Health have no lock and are touched only under it.
2. The request slot has its own lock. It is entered with the tracker's lock held
   (offer, clear) or without it (the worker's :meth:`Tracker.take`); it never calls out,
   so the order is always tracker lock, then slot lock, and never the reverse.
3. No lock is held while a prediction is computed, while the worker waits for a request
   or while a change is validated (:meth:`Tracker.check_parameters` validates a copy
   taken under the lock).
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import Any, Mapping

from anchor_predictor.physics.prediction.predictor import Prediction
from anchor_predictor.physics.prediction.start import PredictionError
from anchor_predictor.physics.schema.parameters import Parameters

from . import parameter_updates
from .altimeter import read_range
from .health import Health
from .inputs import (HEIGHT, PARAMETER, SOIL, SPEED, InputRejected, Outcome, Sample,
                     vertical_speed)
from .latest_slot import LatestSlot
from .measured import Measured
from .requests import Request, Result, timed_prediction
from .settings import Settings
from .soil_messages import SoilValue
from .status import Status
from .timing import check_stamp, clock_jumped_back, stamp_jumped_back


@dataclass(frozen=True)
class Cleared:
    """What a reset cleared: every part's name, and one line for the operator."""

    names: tuple[str, ...]
    summary: str


def _health(name: str) -> property:
    return property(lambda self: getattr(self.health, name),
                    doc=f"The health's ``{name}`` (read only).")


class Tracker:
    """
    Newest measured state, pairing, time-jump handling and request coalescing.

    Thread-safe (the module doc gives the lock rules): inputs may arrive from any thread
    while a worker waits in :meth:`take`. One request at most is pending; a newer one
    replaces it and counts as coalesced. ``params`` is the model parameter set
    predictions use.
    """

    last_result = _health("last_result")
    last_impact_speed = _health("last_impact_speed")
    last_error = _health("last_error")
    last_reset = _health("last_reset")
    predictions_made = _health("predictions_made")
    prediction_errors = _health("prediction_errors")
    inputs_rejected = _health("inputs_rejected")
    rejected_by_kind = _health("rejected_by_kind")
    out_of_order = _health("out_of_order")
    resets = _health("resets")
    range_meanings = _health("range_meanings")

    def __init__(self, params: Parameters, settings: Settings | None = None) -> None:
        self._lock = threading.Lock()
        self.params = params
        self.settings = settings or Settings()
        self.measured = Measured()
        self.health = Health()
        self._slot: LatestSlot[Request, Result | None] = LatestSlot()
        self._last_key: tuple[object, ...] | None = None
        self._seq = 0

    # -- measurements --------------------------------------------------------------

    def height(self, stamp_ns: int, range_m: Any, now_ns: int | None = None,
               min_range: float | None = None, max_range: float | None = None) -> Outcome:
        """
        Take a drop height: sensor_msgs/Range ``range``, m above the mudline.

        Read as REP 117 says (:mod:`.altimeter`): outside a declared span refused, -Inf
        (too close) the height 0, +Inf (no return) ignored.
        """
        m = self.measured
        with self._lock:
            self.health.inputs.received(HEIGHT, stamp_ns)
            reset = self._clock_locked(now_ns)
            try:
                value, meaning = read_range(range_m, min_range, max_range)
                reset = self._check_time_locked(HEIGHT, stamp_ns, now_ns) or reset
            except InputRejected as exc:
                return self._reject_locked(exc, now_ns, reset)
            self.health.range_read(meaning)
            if value is None:
                self.health.inputs.ignored(HEIGHT)
                return Outcome(False, HEIGHT, "range = +Inf: no return (REP 117), no "
                               "height: ignored", reset=reset, ignored=True)
            refused = self._gate_locked(HEIGHT, stamp_ns, value, m.height_order_ns,
                                        now_ns, reset)
            if refused is not None:
                return refused
            m.height_order_ns = stamp_ns
            self._accepted_locked(HEIGHT, stamp_ns)
            if value == 0.0 and not m.takes_zero():
                # "At or below the mudline", not where (rule Z, .dead_reckoning): the
                # state stays; scheduled so that a stale one says why.
                m.zero_held_ns = stamp_ns
                return Outcome(True, HEIGHT, requested=self._schedule_locked(HEIGHT, now_ns),
                               reset=reset)
            m.zero_held_ns = None
            m.height = Sample(stamp_ns, value)
            if m.rest.at_rest and value > 0.0:     # a new drop: its gaps start over
                self.health.inputs.new_drop(HEIGHT, stamp_ns)
            m.rest.clear()          # a new drop (or the state of this one) starts over
            m.dr.restart(m.height, m.speeds, self.settings.input_timeout)
            return Outcome(True, HEIGHT, requested=self._schedule_locked(HEIGHT, now_ns),
                           reset=reset)

    def speed_source(self, present: bool | None) -> None:
        """
        Say whether a speed publisher exists (the node counts them; None: unknown).

        With one, a height before any speed sample waits for it (:mod:`.pairing`);
        without (False, or None as before), it is predicted at speed 0.
        """
        with self._lock:
            self.measured.speed_source = present

    def speed(self, stamp_ns: int, vz: Any, now_ns: int | None = None) -> Outcome:
        """Take a vertical velocity (m/s, z up: ``twist.linear.z``)."""
        m = self.measured
        with self._lock:
            self.health.inputs.received(SPEED, stamp_ns)
            reset = self._clock_locked(now_ns)
            try:
                value = vertical_speed(vz, self.settings.upward_speed_tolerance)
                reset = self._check_time_locked(SPEED, stamp_ns, now_ns) or reset
            except InputRejected as exc:
                return self._reject_locked(exc, now_ns, reset)
            newest_ns = m.speeds[-1].stamp_ns if m.speeds else None
            refused = self._gate_locked(SPEED, stamp_ns, value, newest_ns, now_ns, reset)
            if refused is not None:
                return refused
            reseed = m.gates.take_reseed()
            self._accepted_locked(SPEED, stamp_ns)
            if reseed is not None:      # the reference was the outlier (.gates)
                m.reseeded(reseed, self.settings.input_timeout)
            else:
                # Heave within the tolerance is a hanging anchor: the model's speed >= 0.
                m.speeds.append(Sample(stamp_ns, max(-value, 0.0)))
                m.dr.advance(m.speeds, len(m.speeds) - 1, self.settings.input_timeout)
            m.rest.update(stamp_ns, value, m.dr.in_soil, m.dr.sample, m.dr.depth,
                          self.settings)
            return Outcome(True, SPEED, requested=self._schedule_locked(SPEED, now_ns),
                           reset=reset)

    # -- parameters, settings and soil ---------------------------------------------

    def check_parameters(self, changes: Mapping[str, Any]) -> tuple[Parameters, Settings]:
        """Return the parameter set and settings ``changes`` would give (.parameter_updates)."""
        with self._lock:
            params, settings = self.params, self.settings
        return parameter_updates.updated(params, settings, changes)

    def check_soil(self, text: Any) -> dict[str, SoilValue]:
        """Return the changes of a soil message, checked as a parameter change (InputRejected)."""
        with self._lock:
            params, settings = self.params, self.settings
        return parameter_updates.soil_updated(params, settings, text)[0]

    def apply(self, params: Parameters | None = None, settings: Settings | None = None,
              now_ns: int | None = None, kind: str = PARAMETER, rerun: bool = True) -> bool:
        """
        Install a validated parameter set and/or settings.

        A changed parameter set re-runs the prediction from the current state (unless
        ``rerun`` is False: then :meth:`rerun` does it later); an input of ``kind`` shows
        as rejected no longer. Returns True if a request is pending because of it.
        """
        with self._lock:
            self.health.accepted(kind)
            if settings is not None:
                self.settings = settings
            if params is None or params == self.params:
                return False
            self.params = params
            return rerun and self._schedule_locked("parameters", now_ns)

    def rerun(self, now_ns: int | None = None) -> bool:
        """Request a prediction from the current state if it is a new one (True if so)."""
        with self._lock:
            return self._schedule_locked("parameters", now_ns)

    def soil(self, text: Any, now_ns: int | None = None) -> Outcome:
        """
        Validate and apply a soil message in one step.

        What the replay uses; the node goes through its parameter interface instead, so
        that the change shows in its parameters (and counts it with :meth:`received`).
        """
        with self._lock:
            self.health.inputs.received(SOIL)
            params, settings = self.params, self.settings
        try:
            _, params = parameter_updates.soil_updated(params, settings, text)
        except InputRejected as exc:
            with self._lock:
                return self._reject_locked(exc, now_ns)
        requested = self.apply(params, now_ns=now_ns, kind=SOIL)
        return Outcome(True, SOIL, requested=requested)

    def received(self, kind: str) -> None:
        """Count a message of ``kind`` that does not go through :meth:`soil` (the node's soil)."""
        with self._lock:
            self.health.inputs.received(kind)

    def reject(self, kind: str, reason: str, now_ns: int | None = None) -> None:
        """Count and show a rejection decided outside (e.g. by rclpy's descriptor)."""
        with self._lock:
            self._reject_locked(InputRejected(kind, reason), now_ns)

    # -- time and reset ------------------------------------------------------------

    def reset(self, reason: str) -> Cleared:
        """
        Forget the measured state and any pending request (the ``~/reset`` service).

        Forgets the inputs, dead reckoning, rest state and gate references; counters,
        parameters and the last result stay.
        """
        with self._lock:
            described = self.measured.held()[1]
            names = self._reset_locked(reason)
            if "pending request" in names:
                described.append("a pending request")
            return Cleared(names, ", ".join(described) or "nothing (no measured state)")

    def clock(self, now_ns: int | None) -> str:
        """Tell the tracker the node clock; returns the reset reason if it jumped back."""
        with self._lock:
            return self._clock_locked(now_ns)

    # -- the worker side -----------------------------------------------------------

    def take(self, timeout: float | None = None) -> Request | None:
        """
        Take the pending request, waiting up to ``timeout`` s.

        Taken: no longer pending. None: until one comes or :meth:`stop`; returns None if
        there is none or stopped.
        """
        return self._slot.take(timeout)

    def done(self, request: Request, prediction: Prediction | None = None,
             error: str = "", compute_s: float = 0.0) -> Result | None:
        """Record the outcome of a taken request: a prediction, or the error text."""
        with self._lock:
            if prediction is None:
                self.health.failure(error or "prediction failed")
                result = None
            else:
                result = self.health.result(request, prediction, compute_s)
            self._slot.record(result)
            return result

    def run_pending(self) -> tuple[Request, Prediction | None, str] | None:
        """
        Take and compute the pending request in the calling thread (replay, tests).

        Returns (request, prediction or None, error), or None when nothing is pending.
        """
        request = self.take(timeout=0)
        if request is None:
            return None
        try:
            prediction, compute_s = timed_prediction(request)
        except PredictionError as exc:
            self.done(request, error=str(exc))
            return request, None, str(exc)
        self.done(request, prediction, compute_s=compute_s)
        return request, prediction, ""

    def stop(self) -> None:
        """Wake the worker for good: :meth:`take` returns None from now on."""
        self._slot.stop()

    @property
    def stopped(self) -> bool:
        return self._slot.stopped

    @property
    def requests_coalesced(self) -> int:
        return self._slot.coalesced

    # -- the status ----------------------------------------------------------------

    def status(self, now_ns: int | None = None, values: bool = True) -> Status:
        """Level, message and key values at node time ``now_ns`` (``values``: Health.status)."""
        with self._lock:
            snapshot = self.measured.snapshot(now_ns, self._slot.coalesced, self.settings)
            return self.health.status(snapshot, values)

    # -- internals (lock held) -----------------------------------------------------

    def _reject_locked(self, exc: InputRejected, now_ns: int | None,
                       reset: str = "") -> Outcome:
        self.health.rejected(exc, now_ns)
        return Outcome(False, exc.kind, exc.reason, reset=reset)

    def _gate_locked(self, kind: str, stamp_ns: int, value: float, newest_ns: int | None,
                     now_ns: int | None, reset: str) -> Outcome | None:
        """
        Pass a height or speed sample through the order check and the plausibility gates.

        Return the Outcome of a sample older than the newest of its kind (ignored) or
        refused by the gates; None once the gates have taken it.
        """
        if newest_ns is not None and stamp_ns < newest_ns:
            self.health.ignored_out_of_order(kind)
            return Outcome(False, kind, f"older than the newest {kind}: ignored",
                           reset=reset, ignored=True)
        try:
            self.measured.pass_gates(kind, stamp_ns, value, self.params, self.settings)
        except InputRejected as exc:
            return self._reject_locked(exc, now_ns, reset)
        return None

    def _accepted_locked(self, kind: str, stamp_ns: int) -> None:
        self.health.accepted(kind, stamp_ns)
        self.measured.accepted(stamp_ns)

    def _reset_locked(self, reason: str) -> tuple[str, ...]:
        """Forget the measured state and the pending request; the names of what was held."""
        pending = ("pending request",) if self._slot.clear() else ()
        names = self.measured.clear(self.settings.input_timeout)
        self._last_key = None
        self.health.reset(reason)
        return names + pending

    def _clock_locked(self, now_ns: int | None) -> str:
        if not now_ns:
            return ""
        reason = clock_jumped_back(now_ns, self.measured.last_now_ns, self.settings)
        if reason:
            self._reset_locked(reason)
        self.measured.last_now_ns = now_ns
        return reason

    def _check_time_locked(self, kind: str, stamp_ns: Any, now_ns: int | None) -> str:
        """
        Refuse a bad, stale or future stamp; reset the inputs if it jumped back.

        Rules in :mod:`.timing`; returns the reset reason or "". The age comes first: a
        stale sample is refused without wiping the state.
        """
        check_stamp(kind, stamp_ns, now_ns, self.settings)
        reason = stamp_jumped_back(kind, stamp_ns, self.measured.newest_stamp_ns,
                                   self.settings)
        if reason:
            self._reset_locked(reason)
        return reason

    def _schedule_locked(self, trigger: str, now_ns: int | None) -> bool:
        """Make the current state the pending request, if there is a new one."""
        if self._slot.stopped:
            return False
        state = self.measured.next_state(self.params, self.settings, now_ns)
        if state is None or state.key == self._last_key:
            return False
        self._last_key = state.key
        self._seq += 1
        self._slot.offer(state.request(self._seq, self.params, trigger))
        return True
