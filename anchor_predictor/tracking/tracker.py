"""Measured state in, prediction requests out: the pure core of the ROS node.

No rclpy here. The node (``anchor_predictor.ros.node``) and the bag replay feed the same
:class:`Tracker` with plain values: stamps in integer nanoseconds (ROS or bag time),
heights and speeds as floats, soil updates as text. The tracker validates every input,
pairs height with speed, notices backward time jumps, keeps the one newest prediction
request (counting the ones it supersedes) and reports health.

Pairing rules (also in the README):

* a prediction needs a drop height; the newest accepted height is paired with the
  accepted speed sample whose stamp is nearest to the height's, if the two stamps are
  at most ``node.max_skew`` apart; otherwise there is no new prediction (WARN) until a
  pair exists;
* before any speed has arrived (since start or the last reset) the anchor is taken to
  hang at rest: speed 0;
* the request is stamped with the newer of the two stamps ("newest measurement used");
* an input whose stamp is more than ``node.input_timeout`` older (or newer) than the
  node clock is refused as stale; a state older than that is never predicted from, even
  when a parameter changes (WARN "inputs stale"); the last good prediction stays;
* the node clock going back by more than ``node.time_jump_threshold`` resets the
  inputs; then a stamp is checked for its age (above: a stale one is refused and
  changes nothing); a fresh stamp (or any, with no clock running) older than the newest
  input by more than ``node.time_jump_threshold`` (a looped bag) resets them;
  a slightly older stamp on the same input (reordering) is ignored and counted;
* ``now_ns`` of 0 or None means "clock not running yet" (sim time before the first
  /clock): age checks are skipped, nothing falls back to the wall clock.

Dead reckoning below the mudline: rules in :mod:`.dead_reckoning`.

Heights are of the anchor tip above the mudline (m, >= 0). Vertical velocity is z up
(REP 103), so a falling anchor has negative ``vz``; the model's speed is downward,
``u = -vz``. Upward velocity up to ``node.upward_speed_tolerance`` (heave of a hanging
anchor) is taken as u = 0; beyond it the sample is refused.
"""

from __future__ import annotations

import math
import threading
from collections import deque
from typing import Any, Mapping

from anchor_predictor.physics.parameters import SPECS, ParameterError, Parameters, make_parameters
from anchor_predictor.physics.prediction import Prediction, PredictionError
from anchor_predictor.stamps import NS_PER_S

from .dead_reckoning import DeadReckoning
from .inputs import HEIGHT, PARAMETER, SOIL, SPEED, InputRejected, Outcome, Sample, finite
from .requests import Request, Result, timed_prediction
from .settings import Settings
from .soil_messages import parse_soil
from .health import Health
from .status import OK, WARN, Status

# Speed samples kept for pairing: 0.5 s at 200 Hz.
SPEED_HISTORY = 100


class Tracker(Health):
    """Newest measured state, pairing, time-jump handling and request coalescing.

    Thread-safe: inputs may arrive from any thread while a worker waits in
    :meth:`take`. One request at most is pending; a newer one replaces it and counts as
    coalesced. ``params`` is the model parameter set predictions use.
    """

    def __init__(self, params: Parameters, settings: Settings | None = None):
        self._cv = threading.Condition()
        self.params = params
        self.settings = settings or Settings()
        self._height: Sample | None = None
        self._speeds: deque[Sample] = deque(maxlen=SPEED_HISTORY)
        self._newest_stamp_ns: int | None = None
        self._last_now_ns: int | None = None
        self._pending: Request | None = None
        self._last_key: tuple | None = None
        self._seq = 0
        self._stopped = False
        self._problem = ""            # why the current state gives no new prediction
        self._dr = DeadReckoning()  # from the height _height (see the module doc)
        self._height_order_ns: int | None = None   # newest accepted height stamp
        self._init_health()

    # -- measurements --------------------------------------------------------------

    def height(self, stamp_ns: int, range_m: Any, now_ns: int | None = None,
               min_range: float | None = None, max_range: float | None = None) -> Outcome:
        """A drop height (sensor_msgs/Range ``range``, m above the mudline). When the
        sensor declares a span (``max_range`` > ``min_range``), readings outside it are
        refused as REP 117 says."""
        with self._cv:
            reset = self._clock_locked(now_ns)
            try:
                value = finite(HEIGHT, "range", range_m, "m")
                if value < 0.0:
                    raise InputRejected(HEIGHT, f"range = {value!r} m: must be >= 0 "
                                                "(height of the tip above the mudline)")
                if (min_range is not None and max_range is not None
                        and math.isfinite(min_range) and math.isfinite(max_range)
                        and max_range > min_range
                        and not (min_range <= value <= max_range)):
                    raise InputRejected(HEIGHT, f"range = {value!r} m: outside the sensor's "
                                                f"span [{min_range:g}, {max_range:g}] m")
                reset = self._check_time(HEIGHT, stamp_ns, now_ns) or reset
            except InputRejected as exc:
                return self._reject_locked(exc, now_ns, reset)
            if self._height_order_ns is not None and stamp_ns < self._height_order_ns:
                self.out_of_order += 1
                return Outcome(False, HEIGHT, "older than the newest drop_height: ignored",
                               reset=reset, ignored=True)
            self._height_order_ns = stamp_ns
            self._accepted_locked(HEIGHT, stamp_ns)
            if value == 0.0 and self._dr.running:
                # "At or below the mudline": nothing the dead reckoning does not know.
                return Outcome(True, HEIGHT, reset=reset)
            self._height = Sample(stamp_ns, value)
            self._dr.restart(self._height, self._speeds, self.settings.input_timeout)
            return Outcome(True, HEIGHT, requested=self._schedule_locked(HEIGHT, now_ns),
                           reset=reset)

    def speed(self, stamp_ns: int, vz: Any, now_ns: int | None = None) -> Outcome:
        """A vertical velocity (m/s, z up: ``twist.linear.z``)."""
        with self._cv:
            reset = self._clock_locked(now_ns)
            try:
                value = finite(SPEED, "twist.linear.z", vz, "m/s")
                tolerance = self.settings.upward_speed_tolerance
                if value > tolerance:
                    raise InputRejected(SPEED, f"twist.linear.z = {value!r} m/s: upward "
                                               f"faster than node.upward_speed_tolerance "
                                               f"= {tolerance:g} m/s (z is up, REP 103)")
                reset = self._check_time(SPEED, stamp_ns, now_ns) or reset
            except InputRejected as exc:
                return self._reject_locked(exc, now_ns, reset)
            if self._speeds and stamp_ns < self._speeds[-1].stamp_ns:
                self.out_of_order += 1
                return Outcome(False, SPEED, "older than the newest speed: ignored",
                               reset=reset, ignored=True)
            # Heave within the tolerance is a hanging anchor: the model's speed is >= 0.
            self._speeds.append(Sample(stamp_ns, max(-value, 0.0)))
            self._accepted_locked(SPEED, stamp_ns)
            self._dr.advance(self._speeds, len(self._speeds) - 1, self.settings.input_timeout)
            return Outcome(True, SPEED, requested=self._schedule_locked(SPEED, now_ns),
                           reset=reset)

    # -- parameters and soil -------------------------------------------------------

    def check_parameters(self, changes: Mapping[str, Any]) -> tuple[Parameters, Settings]:
        """The parameter set and settings that ``changes`` (dotted names: model
        parameters and ``node.*``) would give; raises InputRejected (kind parameter)
        with the schema's reason. Names of neither kind are ignored (use_sim_time,
        qos_overrides.*)."""
        with self._cv:
            params, settings = self.params, self.settings
        model = {k: v for k, v in changes.items() if k in SPECS}
        node = {k: v for k, v in changes.items() if k.startswith("node.")}
        try:
            if model:
                values = params.as_dict()
                values.update(model)
                params = make_parameters(values)
            if node:
                settings = settings.updated(node)
        except ParameterError as exc:
            raise InputRejected(PARAMETER, str(exc)) from None
        return params, settings

    def check_soil(self, text: Any) -> dict[str, float]:
        """The changes of a soil message, validated against the current set exactly as a
        parameter change is; raises InputRejected (kind soil)."""
        return self._checked_soil(text)[0]

    def _checked_soil(self, text: Any) -> tuple[dict[str, float], Parameters]:
        """The changes of a soil message and the parameter set they give."""
        changes = parse_soil(text)
        try:
            params, _ = self.check_parameters(changes)
        except InputRejected as exc:
            raise InputRejected(SOIL, exc.reason) from None
        return changes, params

    def apply(self, params: Parameters | None = None, settings: Settings | None = None,
              now_ns: int | None = None, kind: str = PARAMETER) -> bool:
        """Install a validated parameter set and/or settings; a changed parameter set
        re-runs the prediction from the current state. Returns True if a request is
        pending because of it."""
        with self._cv:
            self._rejections.pop(kind, None)
            if settings is not None:
                self.settings = settings
            if params is None or params == self.params:
                return False
            self.params = params
            return self._schedule_locked("parameters", now_ns)

    def soil(self, text: Any, now_ns: int | None = None) -> Outcome:
        """Validate and apply a soil message in one step (what the replay uses; the
        node goes through its parameter interface instead, so the change shows in its
        parameters)."""
        try:
            _, params = self._checked_soil(text)
        except InputRejected as exc:
            with self._cv:
                return self._reject_locked(exc, now_ns)
        requested = self.apply(params, now_ns=now_ns, kind=SOIL)
        return Outcome(True, SOIL, requested=requested)

    def reject(self, kind: str, reason: str, now_ns: int | None = None) -> None:
        """Count and show a rejection decided outside (e.g. by rclpy's descriptor)."""
        with self._cv:
            self._reject_locked(InputRejected(kind, reason), now_ns)

    # -- time ----------------------------------------------------------------------

    def reset(self, reason: str) -> None:
        """Forget the measured state and any pending request (counters and the last
        result stay)."""
        with self._cv:
            self._reset_locked(reason)

    def reset_for_next_drop(self, reason: str) -> str:
        """:meth:`reset` (the ``~/reset`` service), returning what it cleared, one line."""
        with self._cv:
            parts = []
            if self._height is not None:
                parts.append(f"drop_height {self._height.value:g} m")
            if self._speeds:
                parts.append(f"{len(self._speeds)} speed samples")
            if self._dr.in_soil:
                parts.append(f"dead reckoning (tip depth {self._dr.depth:g} m)")
            if self._pending is not None:
                parts.append("a pending request")
            self._reset_locked(reason)
            return ", ".join(parts) or "nothing (no measured state)"

    def clock(self, now_ns: int | None) -> str:
        """Tell the tracker the node clock; returns the reset reason if it jumped back."""
        with self._cv:
            return self._clock_locked(now_ns)

    # -- the worker's side ---------------------------------------------------------

    def take(self, timeout: float | None = None) -> Request | None:
        """The pending request (taken: no longer pending), waiting up to ``timeout`` s
        (None: until one comes or :meth:`stop`); None if there is none or stopped."""
        with self._cv:
            if not self._cv.wait_for(lambda: self._pending is not None or self._stopped,
                                     timeout):
                return None
            if self._stopped:
                return None
            request, self._pending = self._pending, None
            return request

    def done(self, request: Request, prediction: Prediction | None = None,
             error: str = "", compute_s: float = 0.0) -> Result | None:
        """Record the outcome of a taken request: a prediction, or the error text."""
        with self._cv:
            if prediction is None:
                self._prediction_failed_locked(error or "prediction failed")
                return None
            self._prediction_error = ""
            self.predictions_made += 1
            impact = (None if prediction.impact_speed is None
                      else float(prediction.impact_speed))
            if impact is not None:
                self.last_impact_speed = impact
            self.last_result = Result(request, prediction.final_depth, impact,
                                      prediction.time_to_rest,
                                      None if prediction.time_to_impact is None
                                      else float(prediction.time_to_impact),
                                      prediction.max_speed, compute_s)
            return self.last_result

    def run_pending(self) -> tuple[Request, Prediction | None, str] | None:
        """Take and compute the pending request in the calling thread (replay, tests):
        (request, prediction or None, error) or None when nothing is pending."""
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
        with self._cv:
            self._stopped = True
            self._cv.notify_all()

    @property
    def stopped(self) -> bool:
        return self._stopped

    # -- health --------------------------------------------------------------------

    def status(self, now_ns: int | None = None) -> Status:
        """Level, message and key values for /diagnostics at node time ``now_ns``."""
        with self._cv:
            age = (None if self._newest_stamp_ns is None or not now_ns
                   else (now_ns - self._newest_stamp_ns) / NS_PER_S)
            self._expire_rejections_locked(now_ns)
            shown = self._health_problem_locked()
            if shown is not None:
                level, message = shown
            elif self._height is None:
                level, message = WARN, "waiting for drop_height"
            elif age is not None and age > self.settings.input_timeout:
                level, message = WARN, ("inputs stale (older than node.input_timeout); "
                                        "last prediction kept")
            elif self._problem:
                level, message = WARN, self._problem
            elif self.last_result is None:
                level, message = OK, "waiting for the first prediction"
            elif self.last_result.request.in_soil:
                level, message = OK, ("predicting in the soil (dead reckoning from the "
                                      "last altimeter reading)")
            else:
                level, message = OK, "predicting"
            values = self._health_values_locked(age)
            return Status(level, message, values)

    # -- internals (lock held) -----------------------------------------------------

    def _accepted_locked(self, kind: str, stamp_ns: int) -> None:
        self._rejections.pop(kind, None)
        if self._newest_stamp_ns is None or stamp_ns > self._newest_stamp_ns:
            self._newest_stamp_ns = stamp_ns

    def _reset_locked(self, reason: str) -> None:
        self._height = None
        self._speeds.clear()
        self._newest_stamp_ns = None
        self._height_order_ns = None
        self._dr.restart(self._height, self._speeds, self.settings.input_timeout)
        self._pending = None
        self._last_key = None
        self._problem = ""
        self._count_reset_locked(reason)

    def _clock_locked(self, now_ns: int | None) -> str:
        if not now_ns:
            return ""
        reason = ""
        threshold_ns = self.settings.time_jump_threshold * NS_PER_S
        if self._last_now_ns is not None and now_ns < self._last_now_ns - threshold_ns:
            reason = (f"node clock jumped back by "
                      f"{(self._last_now_ns - now_ns) / NS_PER_S:.3f} s")
            self._reset_locked(reason)
        self._last_now_ns = now_ns
        return reason

    def _check_time(self, kind: str, stamp_ns: Any, now_ns: int | None) -> str:
        """Refuse a bad, stale or future stamp; then, for a stamp that passed (or with
        no clock running), reset the inputs if it is older than the newest input by more
        than node.time_jump_threshold. Returns the reset reason ("" if none). The age
        comes first: a stale sample is refused without wiping the state. (The node
        clock going back is :meth:`_clock_locked`'s.)"""
        if isinstance(stamp_ns, bool) or not isinstance(stamp_ns, int) or stamp_ns < 0:
            raise InputRejected(kind, f"header.stamp = {stamp_ns!r}: must be a time "
                                      "(integer ns >= 0)")
        if stamp_ns == 0:
            raise InputRejected(kind, "header.stamp is 0 (unstamped message): stamp it "
                                      "with the measurement time")
        if now_ns:
            age = (now_ns - stamp_ns) / NS_PER_S
            timeout = self.settings.input_timeout
            if age > timeout:
                raise InputRejected(kind, f"stale: stamp {age:.3f} s older than the node "
                                          f"clock (node.input_timeout = {timeout:g} s)")
            if -age > timeout:
                raise InputRejected(kind, f"stamp {-age:.3f} s ahead of the node clock "
                                          f"(node.input_timeout = {timeout:g} s; "
                                          "use_sim_time mismatch?)")
        threshold_ns = self.settings.time_jump_threshold * NS_PER_S
        newest = self._newest_stamp_ns
        if newest is not None and stamp_ns < newest - threshold_ns:
            reason = (f"{kind} stamp {(newest - stamp_ns) / NS_PER_S:.3f} s older than "
                      "the newest input (time jumped back)")
            self._reset_locked(reason)
            return reason
        return ""

    def _schedule_locked(self, trigger: str, now_ns: int | None) -> bool:
        """Make the current state the pending request, if there is one: the dead-
        reckoned soil state when the tip is below the mudline and no height is newer
        than the newest speed sample, else the paired height and speed."""
        height = self._height
        if height is None or self._stopped:
            return False
        newest = self._speeds[-1] if self._speeds else None
        if (self._dr.in_soil and newest is self._dr.sample):
            sample, depth = self._dr.sample, self._dr.depth
            if now_ns and (now_ns - sample.stamp_ns) / NS_PER_S > self.settings.input_timeout:
                self._problem = ("inputs stale (older than node.input_timeout); "
                                 "last prediction kept")
                return False
            self._problem = ""
            return self._request_locked(("soil", height, sample, depth, self.params),
                                        None, sample.value, sample.stamp_ns, height,
                                        sample, trigger, tip_depth=depth,
                                        source="dead reckoning")
        if self._dr.stopped and newest is not None and newest.stamp_ns > height.stamp_ns \
                and now_ns and (now_ns - height.stamp_ns) / NS_PER_S \
                > self.settings.input_timeout:
            self._problem = self._dr.stopped
            return False
        stale_height = ("no fresh drop_height (older than node.input_timeout): "
                        "last prediction kept")
        # The height's age first: once it is stale, the speed history (0.5 s at 200 Hz)
        # may no longer reach back to it, and "not paired" would hide the real cause.
        if now_ns and (now_ns - height.stamp_ns) / NS_PER_S > self.settings.input_timeout:
            self._problem = stale_height
            return False
        speed = None
        if self._speeds:
            speed = min(self._speeds, key=lambda s: abs(s.stamp_ns - height.stamp_ns))
            skew = abs(speed.stamp_ns - height.stamp_ns) / NS_PER_S
            if skew > self.settings.max_skew:
                self._problem = (f"drop_height and speed not paired: stamps more than "
                                 f"node.max_skew = {self.settings.max_skew:g} s apart")
                return False
        # Not older than the height, so fresh too.
        stamp = height.stamp_ns if speed is None else max(height.stamp_ns, speed.stamp_ns)
        self._problem = ""
        return self._request_locked((height, speed, self.params), height.value,
                                    0.0 if speed is None else speed.value, stamp, height,
                                    speed, trigger)

    def _request_locked(self, key: tuple, drop_height: float | None, speed_value: float,
                        stamp: int, height: Sample, speed: Sample | None, trigger: str,
                        **kind) -> bool:
        if key == self._last_key:
            return False
        self._last_key = key
        if self._pending is not None:
            self.requests_coalesced += 1
        self._seq += 1
        self._pending = Request(self._seq, self.params, drop_height, speed_value, stamp,
                                height.stamp_ns, None if speed is None else speed.stamp_ns,
                                trigger, **kind)
        self._cv.notify()
        return True
