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

Dead reckoning below the mudline (the altimeter has no echo there, the IMU goes on):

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
* a range of exactly 0 means "at or below the mudline" (an altimeter that saturates at
  the seabed): while a dead reckoning runs (a speed sample newer than the height it
  starts from has been integrated, no gap) such a reading is accepted but changes
  neither the dead reckoning nor the state, because the integral from the last
  reading knows where below the mudline the tip is and a restart at 0 would lose the
  depth gained since the impact; otherwise it is the height 0 (a mudline state), from
  which the dead reckoning takes over once the integral is positive;
* the integral accumulates the IMU's velocity error (noise and drift, see
  ``drop_simulation``): the error b it has at the last height gives b * T after T s,
  a random walk of intensity q from there on about q * T**1.5 / sqrt(3) (1 sigma), and
  at rest the heave rule rectifies the noise (about 0.4 sigma_u m per s): the longer
  the horizon from the last height, the less the depth is worth.

Heights are of the anchor tip above the mudline (m, >= 0). Vertical velocity is z up
(REP 103), so a falling anchor has negative ``vz``; the model's speed is downward,
``u = -vz``. Upward velocity up to ``node.upward_speed_tolerance`` (heave of a hanging
anchor) is taken as u = 0; beyond it the sample is refused.
"""

from __future__ import annotations

import json
import math
import threading
import time
from collections import OrderedDict, deque
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any, Mapping, Sequence

import yaml

from anchor_predictor.physics.parameters import (SCHEMA, SPECS, ParameterError, Parameters, ParameterSpec,
                         default_params_path, make_parameters, model_values,
                         read_parameter_file)
from anchor_predictor.physics.prediction import Prediction, PredictionError, predict

from anchor_predictor.stamps import NS_PER_S  # noqa: F401 -- re-exported: stamps in ns throughout

# Diagnostic levels, as diagnostic_msgs/DiagnosticStatus.
OK, WARN, ERROR = 0, 1, 2

# Input kinds, as they appear in rejections and diagnostics.
HEIGHT, SPEED, SOIL, PARAMETER = "drop_height", "speed", "soil", "parameter"

# A rejection shows in the status this long (node time, s) unless an accepted input of
# the same kind clears it sooner: long enough for an operator to see it.
REJECTION_HOLD_S = 5.0
# Speed samples kept for pairing: 0.5 s at 200 Hz.
SPEED_HISTORY = 100
# Soil messages: larger texts are refused unread; nesting and entry count are bounded so
# that YAML aliases cannot blow up.
SOIL_MAX_CHARS = 16384
SOIL_MAX_ENTRIES = 64
SOIL_MAX_DEPTH = 4

SETTING_SPECS: tuple[ParameterSpec, ...] = (
    ParameterSpec("node.input_timeout", "s", "Inputs whose stamp is further than this "
                  "from the node clock are stale: refused on arrival, and a state this "
                  "old is not predicted from.", 1.0, minimum=0.0,
                  minimum_inclusive=False, maximum=3600.0),
    ParameterSpec("node.max_skew", "s", "Largest difference between the stamps of the "
                  "drop_height and speed samples paired into one state.", 0.05,
                  minimum=0.0, maximum=10.0),
    ParameterSpec("node.upward_speed_tolerance", "m/s", "Upward velocity (twist.linear.z "
                  "> 0) up to this is heave of a hanging anchor and taken as speed 0; "
                  "more is refused.", 1.5, minimum=0.0, maximum=20.0),
    ParameterSpec("node.time_jump_threshold", "s", "A stamp older than the newest input, "
                  "or a node clock going back, by more than this resets the inputs "
                  "(looped bag).", 1.0, minimum=0.0, minimum_inclusive=False,
                  maximum=86400.0),
    ParameterSpec("node.diagnostic_period", "s", "Period of the /diagnostics status "
                  "(it is also published on every change of level or message).", 1.0,
                  minimum=0.01, maximum=60.0),
)
SETTING_SPECS_BY_NAME = {spec.name: spec for spec in SETTING_SPECS}
FRAME_ID_NAME = "node.frame_id"
FRAME_ID_DEFAULT = "mudline"
FRAME_ID_DESCRIPTION = ("header.frame_id of the profile: the frame in which the tip "
                        "depth is given (positive down from the mudline).")


class InputRejected(ValueError):
    """An input the tracker refuses; ``kind`` is one of drop_height, speed, soil,
    parameter and the message is one line naming the value and the rule."""

    def __init__(self, kind: str, reason: str):
        super().__init__(f"{kind} rejected: {reason}")
        self.kind = kind
        self.reason = reason


@dataclass(frozen=True)
class Settings:
    """The node's own settings (``node.*`` parameters; SI units, see SETTING_SPECS)."""

    input_timeout: float = 1.0
    max_skew: float = 0.05
    upward_speed_tolerance: float = 1.5
    time_jump_threshold: float = 1.0
    diagnostic_period: float = 1.0
    frame_id: str = FRAME_ID_DEFAULT

    def as_dict(self) -> dict[str, Any]:
        """Dotted ROS names to values."""
        return {"node." + f.name: getattr(self, f.name) for f in fields(self)}

    def updated(self, changes: Mapping[str, Any]) -> "Settings":
        """A validated copy with ``changes`` (dotted ``node.*`` names) applied; raises
        ParameterError naming the value and the rule."""
        values = {}
        for name, value in changes.items():
            if name == FRAME_ID_NAME:
                if not isinstance(value, str):
                    raise ParameterError(f"{name} = {value!r}: must be text, "
                                         f"not {type(value).__name__}")
                values["frame_id"] = value
            elif name in SETTING_SPECS_BY_NAME:
                values[name[len("node."):]] = SETTING_SPECS_BY_NAME[name].validate(value)
            else:
                known = ", ".join(list(SETTING_SPECS_BY_NAME) + [FRAME_ID_NAME])
                raise ParameterError(f"{name}: unknown node setting (known: {known})")
        return replace(self, **values)

    @classmethod
    def from_values(cls, values: Mapping[str, Any]) -> "Settings":
        """Settings from a flat params mapping; entries not named ``node.*`` are ignored."""
        return cls().updated({k: v for k, v in values.items() if k.startswith("node.")})


def bundled_defaults() -> dict[str, Any]:
    """The node's declared defaults: every model parameter and node setting with its
    schema default (None: the schema has none), overlaid with the bundled
    ``config/params.yaml`` (names it does not declare are ignored), so that the node runs
    without --params-file on the Figure 3 anchor in Kaolin clay. Without a readable
    bundled file, the schema defaults alone."""
    values: dict[str, Any] = {s.name: s.default for s in SCHEMA + SETTING_SPECS}
    values[FRAME_ID_NAME] = FRAME_ID_DEFAULT
    try:
        flat = read_parameter_file(default_params_path())
    except ParameterError:
        return values
    values.update({k: v for k, v in flat.items() if k in values})
    return values


def load_config(path: str | Path | None) -> tuple[Parameters, Settings, Path]:
    """Model parameters and node settings (``node.*``) as the node starts with them on
    ``--params-file path``: the bundled ``config/params.yaml`` overlaid with the file at
    ``path`` (if given); also the last file read. Raises ParameterError (one line)."""
    flat: dict = {}
    sources = []
    try:
        sources.append(default_params_path())
    except ParameterError:
        if path is None:
            raise
    if path is not None:
        sources.append(Path(path))
    for source in sources:
        flat.update(read_parameter_file(source))
    return make_parameters(model_values(flat)), Settings.from_values(flat), sources[-1]


@dataclass(frozen=True)
class Sample:
    """One accepted measurement: stamp (ns) and value (m for heights, m/s downward for
    speeds)."""

    stamp_ns: int
    value: float


@dataclass(frozen=True)
class Request:
    """A state to predict from, with the parameter set to use."""

    seq: int
    params: Parameters
    drop_height: float | None   # m, tip above the mudline; None for a state in the soil
    speed: float                # m/s, downward
    stamp_ns: int               # newest measurement used
    height_stamp_ns: int        # the height paired, or dead reckoned from
    speed_stamp_ns: int | None  # None: no speed yet, hanging at rest assumed
    trigger: str                # the input that caused it: drop_height, speed, parameters
    tip_depth: float | None = None  # m below the mudline (> 0): dead-reckoned soil state
    source: str = "altimeter"   # "altimeter" (paired height) or "dead reckoning"

    @property
    def in_soil(self) -> bool:
        return self.tip_depth is not None


@dataclass(frozen=True)
class Outcome:
    """What became of one input: accepted (maybe with a new request), ignored, or
    rejected with a reason."""

    accepted: bool
    kind: str
    reason: str = ""
    requested: bool = False     # a new prediction request is pending because of it
    reset: str = ""             # non-empty: the inputs were reset first (why)
    ignored: bool = False       # not used and not an error (reordered sample)


@dataclass(frozen=True)
class Result:
    """The last finished prediction (SI units) and what it was made from."""

    request: Request
    final_depth: float
    impact_speed: float | None      # None: predicted from a state in the soil
    time_to_rest: float
    time_to_impact: float | None    # None: predicted from a state in the soil
    max_speed: float
    compute_s: float


@dataclass(frozen=True)
class Status:
    """Health in diagnostic_msgs terms: level OK/WARN/ERROR, one-line message, key
    values (strings)."""

    level: int
    message: str
    values: tuple[tuple[str, str], ...]


def predict_request(request: Request) -> Prediction:
    """The library prediction for a request (raises PredictionError)."""
    if request.tip_depth is not None:
        return predict(request.params, tip_depth=request.tip_depth, speed=request.speed)
    return predict(request.params, drop_height=request.drop_height, speed=request.speed)


def timed_prediction(request: Request) -> tuple[Prediction, float]:
    """The library prediction for a request and the seconds the model call took (the
    diagnostics' compute_time; a measurement, not a decision, hence perf_counter).
    Raises as :func:`predict_request`."""
    started = time.perf_counter()
    prediction = predict_request(request)
    return prediction, time.perf_counter() - started


def _finite(kind: str, what: str, value: Any, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputRejected(kind, f"{what} = {value!r}: must be a number ({unit})")
    number = float(value)
    if not math.isfinite(number):
        raise InputRejected(kind, f"{what} = {number!r} {unit}: must be finite")
    return number


def _flatten_soil(tree: Mapping, prefix: str, depth: int, out: dict[str, Any]) -> None:
    if depth > SOIL_MAX_DEPTH:
        raise InputRejected(SOIL, f"{prefix or 'message'}: nested too deeply")
    for key, value in tree.items():
        if not isinstance(key, str):
            raise InputRejected(SOIL, f"{prefix}{key!r}: parameter names must be text")
        name = prefix + key
        if isinstance(value, Mapping):
            _flatten_soil(value, name + ".", depth + 1, out)
        else:
            out[name] = value
        if len(out) > SOIL_MAX_ENTRIES:
            raise InputRejected(SOIL, f"more than {SOIL_MAX_ENTRIES} entries")


def _load_document(text: str) -> Any:
    """The JSON or YAML document of a soil message; InputRejected for a syntax error.
    Other parser exceptions (RecursionError on deep nesting, ...) pass through."""
    try:
        # JSON first: YAML 1.1 would read the JSON number 2e3 as a string.
        return json.loads(text)
    except ValueError:
        pass
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1})" if mark is not None else ""
        raise InputRejected(SOIL, "not valid JSON or YAML: "
                            f"{getattr(exc, 'problem', None) or exc}{where}") from None


def parse_soil(text: Any) -> dict[str, float]:
    """The ``soil.*`` changes in a soil message (JSON or YAML mapping, nested
    ``{soil: {density: ...}}`` or dotted ``{soil.density: ...}``), each value checked
    against the schema; integers become floats. Raises InputRejected (kind soil).
    Cross-field rules are checked when the changes are applied (check_parameters)."""
    if not isinstance(text, str):
        raise InputRejected(SOIL, f"message data must be text, not {type(text).__name__}")
    if len(text) > SOIL_MAX_CHARS:
        raise InputRejected(SOIL, f"message is {len(text)} characters long "
                                  f"(at most {SOIL_MAX_CHARS})")
    if not text.strip():
        raise InputRejected(SOIL, "empty message (expected a mapping of soil.* names "
                                  "to values)")
    try:
        document = _load_document(text)
    except InputRejected:
        raise
    except RecursionError:
        raise InputRejected(SOIL, f"nested too deeply to parse (at most "
                                  f"{SOIL_MAX_DEPTH} levels of mappings)") from None
    except Exception as exc:  # a parser failing in any other way refuses the message
        raise InputRejected(SOIL, f"not valid JSON or YAML: {type(exc).__name__}: "
                                  f"{exc}") from None
    if not isinstance(document, Mapping):
        raise InputRejected(SOIL, "expected a mapping of soil.* names to values, got "
                                  f"{type(document).__name__}")
    flat: dict[str, Any] = {}
    _flatten_soil(document, "", 0, flat)
    if not flat:
        raise InputRejected(SOIL, "no parameters in the message")
    changes: dict[str, float] = {}
    for name, value in flat.items():
        if not name.startswith("soil."):
            raise InputRejected(SOIL, f"{name}: only soil.* parameters can be set by "
                                      "the soil message")
        spec = SPECS.get(name)
        if spec is None:
            known = ", ".join(n for n in SPECS if n.startswith("soil."))
            raise InputRejected(SOIL, f"{name}: unknown soil parameter (known: {known})")
        try:
            changes[name] = spec.validate(value)
        except ParameterError as exc:
            raise InputRejected(SOIL, str(exc)) from None
    return changes


def _dr_increment(height: Sample, last: Sample | None, before: Sample | None,
                  sample: Sample) -> tuple[float, float]:
    """(depth gained in m, gap in s) from the last integrated instant to ``sample`` by
    the trapezoidal rule: from ``last`` (the last integrated sample), or for the first
    sample after the height from the height's instant, the speed there interpolated
    from ``before`` (the newest sample at or before it; None: ``sample``'s own)."""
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
    """The tracker's dead reckoning (module doc) from ``height`` over ``speeds``
    (accepted samples in stamp order, downward speeds after the heave rule) as a pure
    function: ([(stamp ns, tip depth m, speed m/s) at each sample newer than the
    height], stopped by a gap longer than ``gap_limit_s``)."""
    depth, last, before, points = -height.value, None, None, []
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


def _fmt(value: float | None, digits: int = 4) -> str:
    return "" if value is None else f"{value:.{digits}f}"


class Tracker:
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
        # Dead reckoning from the height _height (see the module doc): depth _dr_depth at
        # the last integrated speed sample _dr_sample (None: none after the height yet);
        # _dr_stopped says why it stopped (a gap), until the next height.
        self._dr_depth = 0.0
        self._dr_sample: Sample | None = None
        self._dr_stopped = ""
        self._height_order_ns: int | None = None   # newest accepted height stamp
        self.last_impact_speed: float | None = None  # the last one predicted (latched)
        self._prediction_error = ""   # the last prediction failed (cleared by a success)
        self._rejections: OrderedDict[str, tuple[str, int | None]] = OrderedDict()
        self.last_result: Result | None = None
        self.last_error = ""
        self.last_reset = ""
        self.predictions_made = 0
        self.prediction_errors = 0
        self.requests_coalesced = 0
        self.inputs_rejected = 0
        self.rejected_by_kind = {HEIGHT: 0, SPEED: 0, SOIL: 0, PARAMETER: 0}
        self.out_of_order = 0
        self.resets = 0

    # -- measurements --------------------------------------------------------------

    def height(self, stamp_ns: int, range_m: Any, now_ns: int | None = None,
               min_range: float | None = None, max_range: float | None = None) -> Outcome:
        """A drop height (sensor_msgs/Range ``range``, m above the mudline). When the
        sensor declares a span (``max_range`` > ``min_range``), readings outside it are
        refused as REP 117 says."""
        with self._cv:
            reset = self._clock_locked(now_ns)
            try:
                value = _finite(HEIGHT, "range", range_m, "m")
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
            if value == 0.0 and self._dead_reckoning_locked():
                # "At or below the mudline": nothing the dead reckoning does not know.
                return Outcome(True, HEIGHT, reset=reset)
            self._height = Sample(stamp_ns, value)
            self._restart_dead_reckoning_locked()
            return Outcome(True, HEIGHT, requested=self._schedule_locked(HEIGHT, now_ns),
                           reset=reset)

    def speed(self, stamp_ns: int, vz: Any, now_ns: int | None = None) -> Outcome:
        """A vertical velocity (m/s, z up: ``twist.linear.z``)."""
        with self._cv:
            reset = self._clock_locked(now_ns)
            try:
                value = _finite(SPEED, "twist.linear.z", vz, "m/s")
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
            self._dead_reckon_locked(len(self._speeds) - 1)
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
                self.prediction_errors += 1
                self._prediction_error = error or "prediction failed"
                self.last_error = f"prediction: {self._prediction_error}"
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
            for kind, (_, at_ns) in list(self._rejections.items()):
                if now_ns and at_ns and now_ns - at_ns > REJECTION_HOLD_S * NS_PER_S:
                    del self._rejections[kind]
            if self._prediction_error:
                level, message = ERROR, f"prediction failed: {self._prediction_error}"
            elif self._rejections:
                kind, (reason, _) = next(reversed(self._rejections.items()))
                level, message = WARN, f"{kind} rejected: {reason}"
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
            r = self.last_result
            values = (
                ("final_depth (m)", _fmt(r and r.final_depth)),
                # The latched topic's value: a soil state predicts no impact speed.
                ("impact_speed (m/s)", _fmt(self.last_impact_speed)),
                ("time_to_rest (s)", _fmt(r and r.time_to_rest)),
                ("max_speed (m/s)", _fmt(r and r.max_speed)),
                ("compute_time (ms)", _fmt(r and r.compute_s * 1e3, 3)),
                ("input_age (s)", _fmt(age, 3)),
                ("state source", r.request.source if r else ""),
                ("state drop_height (m)", _fmt(r and r.request.drop_height)),
                ("state tip_depth (m)", _fmt(r and r.request.tip_depth)),
                ("state speed (m/s)", _fmt(r and r.request.speed)),
                ("state stamp (ns)", str(r.request.stamp_ns) if r else ""),
                ("predictions_made", str(self.predictions_made)),
                ("requests_coalesced", str(self.requests_coalesced)),
                ("inputs_rejected", str(self.inputs_rejected)),
                *((f"rejected {k}", str(n)) for k, n in self.rejected_by_kind.items()),
                ("inputs_out_of_order", str(self.out_of_order)),
                ("prediction_errors", str(self.prediction_errors)),
                ("resets", str(self.resets)),
                ("last_reset", self.last_reset),
                ("last_error", self.last_error),
            )
            return Status(level, message, values)

    # -- internals (lock held) -----------------------------------------------------

    def _reject_locked(self, exc: InputRejected, now_ns: int | None,
                       reset: str = "") -> Outcome:
        self.inputs_rejected += 1
        self.rejected_by_kind[exc.kind] = self.rejected_by_kind.get(exc.kind, 0) + 1
        self._rejections.pop(exc.kind, None)
        self._rejections[exc.kind] = (exc.reason, now_ns or None)
        self.last_error = str(exc)
        return Outcome(False, exc.kind, exc.reason, reset=reset)

    def _accepted_locked(self, kind: str, stamp_ns: int) -> None:
        self._rejections.pop(kind, None)
        if self._newest_stamp_ns is None or stamp_ns > self._newest_stamp_ns:
            self._newest_stamp_ns = stamp_ns

    def _reset_locked(self, reason: str) -> None:
        self._height = None
        self._speeds.clear()
        self._newest_stamp_ns = None
        self._height_order_ns = None
        self._restart_dead_reckoning_locked()
        self._pending = None
        self._last_key = None
        self._problem = ""
        self.resets += 1
        self.last_reset = reason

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

    def _dead_reckoning_locked(self) -> bool:
        """A dead reckoning runs: from a height, over at least one later speed sample,
        not stopped by a gap."""
        return (self._height is not None and self._dr_sample is not None
                and not self._dr_stopped)

    def _in_soil_locked(self) -> bool:
        """The dead reckoning runs and puts the tip below the mudline."""
        return self._dead_reckoning_locked() and self._dr_depth > 0.0

    def _restart_dead_reckoning_locked(self) -> None:
        """Dead reckoning from the current height (none: forgotten), over the kept speed
        samples newer than it."""
        self._dr_depth = 0.0 if self._height is None else -self._height.value
        self._dr_sample = None
        self._dr_stopped = ""
        if self._height is None:
            return
        for i, sample in enumerate(self._speeds):
            if sample.stamp_ns > self._height.stamp_ns:
                self._dead_reckon_locked(i)

    def _dead_reckon_locked(self, i: int) -> None:
        """Integrate up to the speed sample ``self._speeds[i]`` (trapezoidal rule)."""
        height, sample = self._height, self._speeds[i]
        if height is None or self._dr_stopped or sample.stamp_ns <= height.stamp_ns:
            return
        # The first sample after the height: the speed at the height's instant is
        # interpolated from the newest sample at or before it (if any).
        before = (self._speeds[i - 1] if i > 0
                  and self._speeds[i - 1].stamp_ns <= height.stamp_ns else None)
        increment, gap = _dr_increment(height, self._dr_sample, before, sample)
        if gap > self.settings.input_timeout:
            self._dr_stopped = (f"no fresh drop_height and dead reckoning stopped (speed "
                                f"gap of {gap:.3f} s > node.input_timeout): last "
                                "prediction kept")
            return
        self._dr_depth += increment
        self._dr_sample = sample

    def _schedule_locked(self, trigger: str, now_ns: int | None) -> bool:
        """Make the current state the pending request, if there is one: the dead-
        reckoned soil state when the tip is below the mudline and no height is newer
        than the newest speed sample, else the paired height and speed."""
        height = self._height
        if height is None or self._stopped:
            return False
        newest = self._speeds[-1] if self._speeds else None
        if (self._in_soil_locked() and newest is self._dr_sample):
            sample, depth = self._dr_sample, self._dr_depth
            if now_ns and (now_ns - sample.stamp_ns) / NS_PER_S > self.settings.input_timeout:
                self._problem = ("inputs stale (older than node.input_timeout); "
                                 "last prediction kept")
                return False
            self._problem = ""
            return self._request_locked(("soil", height, sample, depth, self.params),
                                        None, sample.value, sample.stamp_ns, height,
                                        sample, trigger, tip_depth=depth,
                                        source="dead reckoning")
        if self._dr_stopped and newest is not None and newest.stamp_ns > height.stamp_ns \
                and now_ns and (now_ns - height.stamp_ns) / NS_PER_S \
                > self.settings.input_timeout:
            self._problem = self._dr_stopped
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
