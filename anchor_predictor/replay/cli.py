"""``anchor-replay``: run the predictor over rosbag2 recordings, offline or live.

    anchor-replay BAG --out OUT [--params-file FILE] [--remap FROM:=TO ...]
                  [--storage sqlite3|mcap] [--force] [--csv PATH] [--plot PATH]
    anchor-replay BAG --play [--rate R] [--loop [N]] [--remap FROM:=TO ...]

Offline (no ROS graph, no rclpy): the recorded ``/drop_height`` (sensor_msgs/Range),
``/speed`` (geometry_msgs/TwistStamped) and ``/soil`` (std_msgs/String) go in bag-time
order through the node's own :class:`~anchor_predictor.tracking.tracker.Tracker` (validation,
pairing, time-jump resets, soil updates) with the node clock set to the bag time of
each message, as under ``use_sim_time`` with ``ros2 bag play --clock``. After every
input the pending request is computed at once with the tracker's own prediction call,
so no state is coalesced: every state the node could have predicted from gets its
prediction. Every output the node publishes (``/profile``, ``/final_depth``,
``/impact_speed``, ``/diagnostics``; filled as ``node.py`` fills them) is written to the
new bag OUT at the bag time of the input that caused it.

Live (``--play``): the recorded messages are published into the ROS graph at their
recorded timing, ``--rate`` R times as fast, with ``/clock``, for a running ``anchor_predictor_node
--ros-args -p use_sim_time:=true``, like ``ros2 bag play --clock``.

``--remap FROM:=TO`` renames the recorded topic FROM to TO, as ``ros2 bag play
--remap`` does (names are absolute; a missing leading slash is added): a bag that
recorded the altimeter as ``/sensors/altimeter`` replays with
``--remap /sensors/altimeter:=/drop_height``.

Exit status: 0 success; 1 an output could not be written, or the bag broke off
partway (everything before the break is replayed and written); 2 a usage error, an
unreadable bag, a bag with nothing to predict from, or a bad parameter file.
"""

from __future__ import annotations

import argparse
import csv
import math
import signal
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Sequence, TextIO

import numpy as np

from anchor_predictor.bags import io as bags

from anchor_predictor.tracking import outputs
from anchor_predictor.bags.io import BagError, BagReader, BagWriteError, RawMessage
from anchor_predictor.stamps import split_ns, to_ns
from anchor_predictor.physics.parameters import NODE_NAME, ParameterError, Parameters
from anchor_predictor.physics.prediction import Prediction
# load_config: the node's start configuration, shared with it (tracking.py).
from anchor_predictor.tracking.tracker import (HEIGHT, NS_PER_S, SOIL, SPEED, Outcome, Request, Sample,
                       Settings, Status, Tracker, dead_reckon, load_config)

PROG = "anchor-replay"


def _absolute(name: str) -> str:
    return name if name.startswith("/") else "/" + name


# The node's inputs under the root namespace, as `ros2 bag record` names them.
INPUT_KINDS = {"/drop_height": HEIGHT, "/speed": SPEED, "/soil": SOIL}
INPUT_TYPES = bags.INPUT_TYPES
# The node's outputs under the root namespace and their QoS (outputs.OUTPUTS), recorded
# in OUT so that `ros2 bag play OUT` offers them the way the node does.
OUTPUT_TYPES = {_absolute(topic): msgtype
                for topic, (msgtype, _) in outputs.OUTPUTS.items()}
OUTPUT_QOS = {_absolute(topic): bags.qos(reliable=spec.reliable,
                                         transient_local=spec.transient_local,
                                         depth=spec.depth)
              for topic, (_, spec) in outputs.OUTPUTS.items()}
# How many individual problems the summary lists before it only counts.
LIST_LIMIT = 12


class ReplayError(RuntimeError):
    """A replay that cannot run (one-line message for the user)."""


# -- configuration ------------------------------------------------------------------


def parse_remaps(items: Iterable[str]) -> dict[str, str]:
    """``FROM:=TO`` strings to {recorded name: name replayed as} (absolute names)."""
    remaps: dict[str, str] = {}
    for item in items:
        source, sep, target = item.partition(":=")
        if not sep or not source.strip() or not target.strip():
            raise ReplayError(f"--remap {item!r}: expected FROM:=TO, e.g. "
                              "/sensors/altimeter:=/drop_height")
        remaps[_absolute(source.strip())] = _absolute(target.strip())
    targets = list(remaps.values())
    doubled = sorted({t for t in targets if targets.count(t) > 1})
    if doubled:
        raise ReplayError(f"--remap: several recorded topics renamed to {doubled[0]}")
    return remaps


def _stamp(header) -> int:
    return to_ns(header.stamp)


# -- output messages ------------------------------------------------------------------


def profile_cdr(request: Request, prediction: Prediction, frame_id: str) -> bytes:
    """/profile with the contents node.py publishes (outputs.profile_contents),
    serialized."""
    c = outputs.profile_contents(request, prediction, frame_id)
    return bags.joint_trajectory_cdr(c.stamp_ns, c.frame_id, c.joint_names, c.depth,
                                     c.speed, c.acceleration, c.time_from_start_ns)


def float64_cdr(value: float) -> bytes:
    """std_msgs/msg/Float64, serialized."""
    return bags.serialize(bags.typestore().types["std_msgs/msg/Float64"](data=float(value)),
                          "std_msgs/msg/Float64")


def diagnostics_cdr(status: Status, now_ns: int) -> bytes:
    """/diagnostics with the contents node.py publishes (outputs.status_fields) for a
    node named anchor_predictor in the root namespace, stamped with the node clock."""
    types = bags.typestore().types
    fields = outputs.status_fields(status, NODE_NAME)
    array = types["diagnostic_msgs/msg/DiagnosticArray"](
        header=bags.header_message(outputs.diagnostics_stamp_ns(now_ns), ""),
        status=[types["diagnostic_msgs/msg/DiagnosticStatus"](
            level=fields.level, name=fields.name, message=fields.message,
            hardware_id=fields.hardware_id,
            values=[types["diagnostic_msgs/msg/KeyValue"](key=k, value=v)
                    for k, v in fields.values])])
    return bags.serialize(array, "diagnostic_msgs/msg/DiagnosticArray")


# -- the offline replay ---------------------------------------------------------------


@dataclass(frozen=True)
class Problem:
    """An input message that was refused or could not be used."""

    where: str          # "/speed message #12"
    bag_time_ns: int
    reason: str


@dataclass(frozen=True)
class Record:
    """One prediction the replay made (``prediction`` None: the model refused the state,
    ``error`` says why)."""

    bag_time_ns: int
    request: Request
    prediction: Prediction | None
    error: str = ""


@dataclass
class ReplayRun:
    """What an offline replay read, decided and wrote (stamps and bag times in ns)."""

    bag: Path
    storage: str
    start_ns: int
    end_ns: int
    topics: dict[str, str]            # recorded topic -> type, as in the bag
    inputs_read: dict[str, int]       # node input topic -> messages read
    records: list[Record] = field(default_factory=list)
    rejected: list[Problem] = field(default_factory=list)   # refused by the tracker
    skipped: list[Problem] = field(default_factory=list)    # never reached the tracker
    ignored: list[Problem] = field(default_factory=list)    # out of order, not an error
    resets: list[Problem] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    outputs_written: dict[str, int] = field(default_factory=dict)
    heights: list[tuple[int, float]] = field(default_factory=list)  # accepted (stamp, m)
    speeds: list[tuple[int, float]] = field(default_factory=list)   # accepted (stamp, vz)
    soil_updates: list[int] = field(default_factory=list)  # bag times of applied soil
    broken: str = ""                  # why the bag broke off, if it did
    tracker: Tracker | None = None

    @property
    def predictions(self) -> list[Record]:
        return [r for r in self.records if r.prediction is not None]

    @property
    def final(self) -> Record | None:
        good = self.predictions
        return good[-1] if good else None


class OutputBag:
    """The outputs of a replay written as a bag (see :class:`bags.BagWriter`)."""

    def __init__(self, path: str | Path, *, storage: str, force: bool,
                 custom_data: dict[str, str]):
        self.writer = bags.BagWriter(path, storage=storage, force=force,
                                     custom_data=custom_data)

    def __enter__(self) -> "OutputBag":
        self.writer.__enter__()
        for topic, msgtype in OUTPUT_TYPES.items():
            self.writer.add_topic(topic, msgtype, [OUTPUT_QOS[topic]])
        return self

    def __exit__(self, *exc) -> None:
        self.writer.__exit__(*exc)

    def prediction(self, bag_time_ns: int, request: Request, prediction: Prediction,
                   frame_id: str) -> None:
        final_depth, impact_speed = outputs.scalar_results(prediction)
        self.writer.write_raw("/profile", bag_time_ns,
                              profile_cdr(request, prediction, frame_id))
        self.writer.write_raw("/final_depth", bag_time_ns, float64_cdr(final_depth))
        if impact_speed is not None:   # as the node: none from a state in the soil
            self.writer.write_raw("/impact_speed", bag_time_ns, float64_cdr(impact_speed))

    def status(self, now_ns: int, status: Status) -> None:
        self.writer.write_raw("/diagnostics", now_ns, diagnostics_cdr(status, now_ns))

    @property
    def counts(self) -> dict[str, int]:
        return dict(self.writer.counts)


class _Diagnostics:
    """The node's /diagnostics rule: on every change of level or message, and every
    ``node.diagnostic_period`` of node time (here bag time, from the bag's start)."""

    def __init__(self, tracker: Tracker, sink, start_ns: int):
        self.tracker, self.sink = tracker, sink
        self.last: tuple[int, str] | None = None
        self.next_ns = start_ns + self._period_ns()

    def _period_ns(self) -> int:
        return round(self.tracker.settings.diagnostic_period * NS_PER_S)

    def publish(self, now_ns: int, force: bool = False) -> None:
        status = self.tracker.status(now_ns)
        key = (status.level, status.message)
        if not force and key == self.last:
            return
        self.last = key
        if self.sink is not None:
            self.sink.status(now_ns, status)

    def tick(self, now_ns: int) -> None:
        """Periodic statuses due up to ``now_ns``."""
        while self.next_ns <= now_ns:
            self.publish(self.next_ns, force=True)
            self.next_ns += self._period_ns()


def _decode(raw: RawMessage, expected: str, run: ReplayRun):
    """The message object, or None (recorded in ``run.skipped``) for a message of another
    type or one that does not deserialize: the node would never receive it."""
    if raw.msgtype != expected:
        run.skipped.append(Problem(raw.where, raw.timestamp,
                                   f"type {raw.msgtype}, expected {expected}"))
        return None
    try:
        return bags.deserialize(raw)
    except BagError as exc:
        run.skipped.append(Problem(raw.where, raw.timestamp, str(exc)))
        return None


def _feed(tracker: Tracker, kind: str, msg, now_ns: int) -> Outcome:
    """One input into the tracker, with the fields node.py's callbacks pass."""
    if kind == HEIGHT:
        return tracker.height(_stamp(msg.header), float(msg.range), now_ns,
                              float(msg.min_range), float(msg.max_range))
    if kind == SPEED:
        return tracker.speed(_stamp(msg.header), float(msg.twist.linear.z), now_ns)
    return tracker.soil(msg.data, now_ns)


def replay(bag_path: str | Path, params: Parameters, settings: Settings | None = None,
           remaps: dict[str, str] | None = None, sink: OutputBag | None = None) -> ReplayRun:
    """Replay a bag offline through the node's tracker; outputs go to ``sink`` (None:
    only the returned :class:`ReplayRun`). Raises BagError for an unreadable bag and
    ReplayError for a bag without drop heights; a bag that breaks off partway ends the
    replay there with ``run.broken`` set."""
    remaps = remaps or {}
    with BagReader(bag_path) as reader:
        renamed, source = _renamed_topics(reader, remaps)
        run = ReplayRun(Path(bag_path), reader.storage, reader.start_time, reader.end_time,
                        {t: info.msgtype for t, info in reader.topics.items()},
                        {t: 0 for t in INPUT_KINDS})
        if reader.opened_file is not None:
            run.warnings.append(f"no metadata.yaml (recording interrupted?): read "
                                f"{reader.opened_file.name} directly")
        _check_topics(run, renamed, source)
        tracker = Tracker(params, settings)
        run.tracker = tracker
        diagnostics = _Diagnostics(tracker, sink, reader.start_time)
        wanted = [source[t] for t in INPUT_KINDS if t in source]
        try:
            for raw in reader.messages(wanted):
                topic = remaps.get(raw.topic, raw.topic)
                now = raw.timestamp
                diagnostics.tick(now)
                run.inputs_read[topic] += 1
                kind = INPUT_KINDS[topic]
                msg = _decode(raw, INPUT_TYPES[topic], run)
                if msg is None:
                    continue
                outcome = _feed(tracker, kind, msg, now)
                # Also on a refused input: the node clock can have jumped back first.
                if outcome.reset:
                    run.resets.append(Problem(raw.where, now, outcome.reset))
                _note(run, raw, kind, msg, outcome)
                diagnostics.publish(now)
                done = tracker.run_pending()
                if done is None:
                    continue
                request, prediction, error = done
                run.records.append(Record(now, request, prediction, error))
                if prediction is not None and sink is not None:
                    sink.prediction(now, request, prediction, tracker.settings.frame_id)
                diagnostics.publish(now)
        except BagWriteError:
            raise               # the output failed, not the input bag
        except BagError as exc:
            run.broken = str(exc)
    if sink is not None:
        run.outputs_written = sink.counts
    return run


def _renamed_topics(reader: BagReader, remaps: dict[str, str]):
    """{name after --remap: TopicInfo} and {name after --remap: recorded name}."""
    renamed, source = {}, {}
    for topic, info in reader.topics.items():
        name = remaps.get(topic, topic)
        if name in source:
            raise ReplayError(f"--remap: {source[name]} and {topic} would both be {name}")
        renamed[name], source[name] = info, topic
    return renamed, source


def _check_topics(run: ReplayRun, renamed: dict, source: dict[str, str]) -> None:
    listing = ", ".join(f"{t} ({run.topics[t]})" for t in sorted(run.topics)) or "none"
    height = renamed.get("/drop_height")
    if height is None or INPUT_TYPES["/drop_height"] not in height.msgtypes:
        found = "no /drop_height topic" if height is None else \
            f"/drop_height of type {height.msgtype}, not {INPUT_TYPES['/drop_height']}"
        raise ReplayError(f"{run.bag}: {found}, nothing to predict from (topics in the "
                          f"bag: {listing}; rename one with --remap FROM:=/drop_height)")
    for topic in ("/speed", "/soil"):
        info = renamed.get(topic)
        if info is None:
            run.warnings.append(
                f"no {topic} topic in the bag: " +
                ("the anchor is taken to hang at rest (speed 0), as the node does before "
                 "any speed arrives" if topic == "/speed"
                 else "the soil of the parameter file is used throughout"))
        elif INPUT_TYPES[topic] not in info.msgtypes:
            run.warnings.append(f"{source[topic]} has type {info.msgtype}, not "
                                f"{INPUT_TYPES[topic]}: its {info.count} messages are "
                                "skipped")
    extra = sorted(t for t in renamed if t not in INPUT_KINDS)
    if extra:
        run.warnings.append("ignored topics (not node inputs): " + ", ".join(
            source[t] if source[t] == t else f"{source[t]} (as {t})" for t in extra))


def _note(run: ReplayRun, raw: RawMessage, kind: str, msg, outcome: Outcome) -> None:
    if outcome.ignored:
        run.ignored.append(Problem(raw.where, raw.timestamp, outcome.reason))
    elif not outcome.accepted:
        run.rejected.append(Problem(raw.where, raw.timestamp, outcome.reason))
    elif kind == HEIGHT:
        run.heights.append((_stamp(msg.header), float(msg.range)))
    elif kind == SPEED:
        run.speeds.append((_stamp(msg.header), float(msg.twist.linear.z)))
    else:
        run.soil_updates.append(raw.timestamp)


# -- what the recording measured after impact -------------------------------------------


@dataclass(frozen=True)
class SoilSeries:
    """Measured downward speed against tip depth after impact (Figure 4a of the paper),
    with the prediction made from the last state above the mudline.

    The tip depth is not measured in the soil: it is the integral of the measured
    downward speed from the last altimeter reading above the mudline, where the depth
    is minus that height, by the tracker's rule (tracking.dead_reckon). The series runs from the first sample at or below the mudline
    to the first one at rest (downward speed <= 0)."""

    time_s: np.ndarray            # since the bag's start
    depth_m: np.ndarray
    measured_speed_m_s: np.ndarray
    predicted_speed_m_s: np.ndarray   # the prediction's speed at the same depths
    prediction: Record                # made from the last state above the mudline
    mudline_speed_m_s: float          # measured, interpolated where the depth is 0


def soil_series(run: ReplayRun) -> SoilSeries | None:
    """The measured speed after impact, or None when the recording holds none."""
    above = [(s, h) for s, h in run.heights if h > 0.0]
    if not above or len(run.speeds) < 2:
        return None
    t_h, height = above[-1]
    # The tracker's own dead reckoning (heave rule, interpolation at the height's
    # instant, trapezoids, a gap stops it), from the last reading above the mudline.
    settings = run.tracker.settings if run.tracker is not None else Settings()
    points, _ = dead_reckon(Sample(t_h, height),
                            [Sample(s, max(-v, 0.0)) for s, v in run.speeds],
                            settings.input_timeout)
    if len(points) < 2:
        return None
    t = np.array([p[0] for p in points], dtype=np.float64)
    depth = np.array([p[1] for p in points])
    u = np.array([p[2] for p in points])
    in_soil = np.flatnonzero(depth >= 0.0)
    if in_soil.size == 0:
        return None
    first = in_soil[0]
    stopped = np.flatnonzero(u[first:] <= 0.0)
    last = first + (stopped[0] if stopped.size else u.size - first - 1)
    if last - first < 1:
        return None
    made_above = [r for r in run.predictions
                  if r.request.drop_height is not None and r.request.drop_height > 0.0]
    if not made_above:
        return None
    pred = made_above[-1]
    prof = pred.prediction.profile
    soil = prof.depth >= 0.0
    sel = slice(first, last + 1)
    depths = depth[sel]
    # Past the predicted rest the prediction's speed is 0.
    predicted = np.interp(depths, prof.depth[soil], prof.speed[soil], right=0.0)
    # The depth grows with time until rest, so it can be interpolated in.
    at_mudline = float(np.interp(0.0, depth[: first + 1], u[: first + 1])) if first else \
        float(u[first])
    return SoilSeries((t[sel] - run.start_ns) / NS_PER_S, depths, u[sel], predicted, pred,
                      at_mudline)


# -- CSV and figure ---------------------------------------------------------------------


PREDICTION_COLUMNS = ("bag_time_s", "bag_time_ns", "stamp_ns", "trigger", "source",
                      "drop_height_m", "tip_depth_m", "speed_m_s", "final_depth_m",
                      "impact_speed_m_s", "time_to_impact_s", "time_to_rest_s", "error")


def _cell(value) -> str:
    return "" if value is None else repr(value)


def write_csv(path: str | Path, run: ReplayRun) -> list[Path]:
    """One row per prediction (``PREDICTION_COLUMNS``; bag time from the bag's start;
    ``source`` altimeter or dead reckoning; a state in the soil has ``tip_depth_m`` and
    no ``drop_height_m``, and its prediction no impact speed or time to impact);
    where the recording measured speed after impact, also ``<stem>_speed_depth.csv``
    (depth, measured and predicted downward speed). Returns the files written."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as handle:
        out = csv.writer(handle)
        out.writerow(PREDICTION_COLUMNS)
        for r in run.records:
            p, q = r.prediction, r.request
            out.writerow([f"{(r.bag_time_ns - run.start_ns) / NS_PER_S:.6f}", r.bag_time_ns,
                          q.stamp_ns, q.trigger, q.source, _cell(q.drop_height),
                          _cell(q.tip_depth), repr(q.speed),
                          _cell(p and p.final_depth), _cell(p and p.impact_speed),
                          _cell(p and p.time_to_impact), _cell(p and p.time_to_rest),
                          r.error])
    written = [path]
    series = soil_series(run)
    if series is not None:
        second = path.with_name(path.stem + "_speed_depth.csv")
        with second.open("w", newline="", encoding="utf-8") as handle:
            out = csv.writer(handle)
            out.writerow(("bag_time_s", "depth_m", "measured_speed_m_s",
                          "predicted_speed_m_s"))
            for row in zip(series.time_s, series.depth_m, series.measured_speed_m_s,
                           series.predicted_speed_m_s):
                out.writerow([f"{row[0]:.6f}"] + [repr(float(v)) for v in row[1:]])
        written.append(second)
    return written


def write_plot(path: str | Path, run: ReplayRun) -> Path:
    """PNG of an offline replay: (a) predicted final depth and (b) predicted impact
    speed against time through the installation, (c) what was measured (tip depth and
    downward speed), and, where the recording measured speed after impact, (d) measured
    and predicted speed against depth in the clay (the paper's Figure 4a view). Time is
    from the bag's start (s); depth is on a downward axis."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    path = Path(path)
    series = soil_series(run)
    fig = Figure(figsize=(14.0 if series else 9.0, 8.6), dpi=130, layout="constrained")
    FigureCanvasAgg(fig)
    grid = fig.add_gridspec(3, 2 if series else 1, width_ratios=[1.5, 1] if series else [1])
    ax_d = fig.add_subplot(grid[0, 0])
    ax_i = fig.add_subplot(grid[1, 0], sharex=ax_d)
    ax_m = fig.add_subplot(grid[2, 0], sharex=ax_d)
    t0 = run.start_ns

    def seconds(ns) -> np.ndarray:
        return (np.asarray(ns, dtype=np.int64) - t0) / NS_PER_S

    good = run.predictions
    t_pred = seconds([r.bag_time_ns for r in good])
    finals = np.array([r.prediction.final_depth for r in good])
    # Predictions from a state in the soil have no impact speed: the one published
    # before them stays (the node's latched topic), so the step holds.
    with_impact = [r for r in good if r.prediction.impact_speed is not None]
    t_impact = seconds([r.bag_time_ns for r in with_impact])
    impacts = np.array([r.prediction.impact_speed for r in with_impact])
    t_heights = seconds([s for s, _ in run.heights])
    heights = np.array([h for _, h in run.heights])
    t_speeds = seconds([s for s, _ in run.speeds])
    speeds = -np.array([v for _, v in run.speeds])

    # Predictions hold until the next one: steps, with a dot where each was made.
    for ax, times, values, colour, label in (
            (ax_d, t_pred, finals, "tab:red", "predicted final tip depth"),
            (ax_i, t_impact, impacts, "tab:orange", "predicted impact speed")):
        ax.step(times, values, where="post", color=colour, lw=1.5, label=label)
        ax.plot(times, values, ".", color=colour, ms=3)
        ax.margins(y=0.25)
    ax_d.set_ylabel("final tip depth (m)")
    ax_d.invert_yaxis()
    ax_d.set_title("(a) predicted final depth against time", loc="left")
    ax_i.set_ylabel("impact speed (m/s)")
    ax_i.set_title("(b) predicted impact speed against time", loc="left")
    if good:
        ax_d.annotate(f"last: {finals[-1]:.2f} m", (t_pred[-1], finals[-1]),
                      xytext=(6, 0), textcoords="offset points", va="center",
                      fontsize=8, color="tab:red")
    if with_impact:
        ax_i.annotate(f"last: {impacts[-1]:.2f} m/s", (t_impact[-1], impacts[-1]),
                      xytext=(6, 0), textcoords="offset points", va="center",
                      fontsize=8, color="tab:orange")
    if series is not None:
        ax_i.axhline(series.mudline_speed_m_s, color="tab:green", lw=1.0, ls="--",
                     label=f"measured at the mudline: {series.mudline_speed_m_s:.2f} m/s")
        ax_d.axhline(series.depth_m[-1], color="tab:green", lw=1.0, ls="--",
                     label=f"measured rest (integrated speed): {series.depth_m[-1]:.2f} m")

    ax_m.plot(t_heights, -heights, ".", color="tab:blue", ms=3,
              label="tip depth: minus altimeter height")
    if series is not None:
        ax_m.plot(series.time_s, series.depth_m, ".", color="tab:green", ms=3,
                  label="tip depth: integrated speed")
    ax_m.axhline(0.0, color="0.35", lw=0.9, ls="--")
    ax_m.set_ylabel("tip depth (m)")
    ax_m.invert_yaxis()
    ax_m.set_xlabel("time since the start of the recording (s)")
    ax_m.set_title("(c) measured", loc="left")
    ax_s = ax_m.twinx()
    ax_s.plot(t_speeds, speeds, "-", color="0.45", lw=1.0,
              label="downward speed (-twist.linear.z)")
    ax_s.set_ylabel("downward speed (m/s)", color="0.35")
    handles = ax_m.get_legend_handles_labels()
    extra = ax_s.get_legend_handles_labels()
    ax_m.legend(handles[0] + extra[0], handles[1] + extra[1], fontsize=8, loc="center left",
                framealpha=0.9)

    events = [(seconds(t), "soil") for t in run.soil_updates]
    events += [(seconds(p.bag_time_ns), "reset") for p in run.resets]
    if series is not None:
        events.append((series.time_s[0], "impact"))
    for when, label in events:
        for ax in (ax_d, ax_i, ax_m):
            ax.axvline(when, color="tab:purple", lw=0.8, ls=":")
        ax_d.annotate(label, xy=(when, 1.0), xycoords=("data", "axes fraction"),
                      xytext=(2, -2), textcoords="offset points", ha="left", va="top",
                      fontsize=7.5, color="tab:purple")

    axes = [ax_d, ax_i, ax_m]
    if series is not None:
        ax_c = fig.add_subplot(grid[:, 1])
        axes.append(ax_c)
        pred = series.prediction
        prof = pred.prediction.profile
        soil = prof.depth >= 0.0
        ax_c.plot(prof.speed[soil], prof.depth[soil], "-", color="tab:red", lw=1.8,
                  label=f"predicted from the last state above the mudline\n"
                        f"(height {pred.request.drop_height:.2f} m at "
                        f"{seconds(pred.request.stamp_ns):.2f} s)")
        ax_c.plot(series.measured_speed_m_s, series.depth_m, "o", ms=3.5, mfc="none",
                  color="tab:green", label="measured: IMU speed, depth from its integral")
        ax_c.plot(0.0, pred.prediction.final_depth, "s", ms=5, color="tab:red",
                  clip_on=False)
        ax_c.annotate(f"{pred.prediction.final_depth:.2f} m",
                      (0.0, pred.prediction.final_depth), xytext=(6, -10),
                      textcoords="offset points", fontsize=8, color="tab:red")
        soil_states = [r for r in good if r.request.in_soil]
        if soil_states:   # the in-soil predictions: each state's own profile start
            ax_c.plot([r.request.speed for r in soil_states],
                      [r.request.tip_depth for r in soil_states], "+", ms=4,
                      color="tab:purple", label="dead-reckoned states predicted from")
            last = soil_states[-1].prediction.final_depth
            ax_c.plot(0.0, last, "D", ms=5, color="tab:purple", clip_on=False,
                      label=f"last prediction in the soil: {last:.2f} m")
        ax_c.set_xlabel("downward speed u (m/s)")
        ax_c.set_ylabel("tip depth below the mudline d (m)")
        ax_c.set_xlim(left=0.0)
        ax_c.set_ylim(max(prof.depth[soil].max(), series.depth_m.max()) * 1.05, 0.0)
        ax_c.set_title("(d) speed against depth in the clay", loc="left")
    for ax in axes:
        ax.grid(True, color="0.85", lw=0.7)
        ax.set_axisbelow(True)
        if ax is not ax_m:
            ax.legend(fontsize=8, loc="upper left" if ax is ax_c else "best",
                      framealpha=0.9)
    p = run.tracker.params
    fig.suptitle(f"Replay of {'/'.join(run.bag.parts[-2:])}: {len(good)} predictions from "
                 f"{sum(run.inputs_read.values())} inputs;  anchor {p.anchor_mass / 1e3:g} t, "
                 f"R = {p.anchor_radius:g} m, length {p.anchor_length:g} m;  soil at the "
                 f"end: k = {p.soil_strength_gradient:g} Pa/m, s$_{{u0}}$ = "
                 f"{p.soil_mudline_strength:g} Pa, $\\alpha$ = {p.soil_adhesion_factor:g}, "
                 f"$\\lambda$ = {p.soil_rate_parameter:g}", fontsize=9.5)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, format="png")
    return path


# -- summary ----------------------------------------------------------------------------


def _list(title: str, problems: Sequence[Problem], stream: TextIO) -> None:
    if not problems:
        return
    stream.write(f"{title}: {len(problems)}\n")
    for p in problems[:LIST_LIMIT]:
        stream.write(f"  {p.where}: {p.reason}\n")
    if len(problems) > LIST_LIMIT:
        stream.write(f"  ... and {len(problems) - LIST_LIMIT} more\n")


def _write_prediction(title: str, record: Record, run: ReplayRun, out: TextIO) -> None:
    p, q = record.prediction, record.request
    if q.in_soil:
        state = f"tip {q.tip_depth:.3f} m below the mudline by dead reckoning"
        result = f"rest in {p.time_to_rest:.3f} s"
    else:
        state = f"height {q.drop_height:.3f} m"
        result = (f"impact speed {p.impact_speed:.3f} m/s, impact in "
                  f"{p.time_to_impact:.3f} s, rest in {p.time_to_rest:.3f} s")
    out.write(f"{title} (from the state stamped "
              f"{(q.stamp_ns - run.start_ns) / NS_PER_S:.3f} s into the bag: {state}, "
              f"downward speed {q.speed:.3f} m/s):\n"
              f"  final tip depth {p.final_depth:.3f} m, {result}\n")


def print_summary(run: ReplayRun, out: TextIO, params_path: Path) -> None:
    read = ", ".join(f"{t} {n}" for t, n in run.inputs_read.items())
    duration = max(run.end_ns - run.start_ns, 0) / NS_PER_S
    out.write(f"{run.bag} ({run.storage}, {duration:.3f} s); parameters {params_path}\n")
    out.write(f"inputs read: {sum(run.inputs_read.values())} ({read})\n")
    failed = len(run.records) - len(run.predictions)
    out.write(f"predictions {'written' if run.outputs_written else 'made'}: "
              f"{len(run.predictions)}"
              + (f" (and {failed} states the model refused)" if failed else "") + "\n")
    _list("rejected inputs", run.rejected, out)
    _list("skipped messages", run.skipped, out)
    _list("out-of-order inputs ignored", run.ignored, out)
    _list("input resets", run.resets, out)
    for r in [r for r in run.records if r.prediction is None][:LIST_LIMIT]:
        out.write(f"  no prediction at bag time {r.bag_time_ns}: {r.error}\n")
    if run.outputs_written:
        out.write("outputs: " + ", ".join(f"{t} {n}" for t, n in
                                          run.outputs_written.items()) + "\n")
    final = run.final
    if final is None:
        out.write("final prediction: none\n")
        return
    _write_prediction("final prediction", final, run, out)
    if final.request.in_soil:
        above = [r for r in run.predictions if not r.request.in_soil]
        if above:
            _write_prediction("last prediction above the mudline", above[-1], run, out)
    series = soil_series(run)
    if series is not None:
        out.write(f"measured after impact: {series.depth_m.size} speed samples in the "
                  f"clay; measured speed at the mudline {series.mudline_speed_m_s:.2f} "
                  f"m/s, tip at rest near {series.depth_m[-1]:.2f} m (integrated speed)\n")


# -- live playback ------------------------------------------------------------------------


def play(bag_path: str | Path, *, rate: float = 1.0, loops: int = 1,
         remaps: dict[str, str] | None = None, clock_rate: float = 100.0,
         wait: float = 3.0, out: TextIO = sys.stdout, err: TextIO = sys.stderr) -> int:
    """Publish the bag's messages at recorded timing / ``rate`` with /clock (bag time);
    ``loops`` passes (0: until SIGINT or SIGTERM). Waits up to ``wait`` s for a
    subscriber on each node input first. Returns the exit status."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    remaps = remaps or {}
    reader = BagReader(bag_path)
    stop = threading.Event()
    previous = {s: signal.signal(s, lambda *_: stop.set())
                for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        rclpy.init(args=[], signal_handler_options=SignalHandlerOptions.NO)
        try:
            node = rclpy.create_node("anchor_replay")
            try:
                return _play(node, reader, stop, rate, loops, remaps, clock_rate, wait,
                             out, err)
            finally:
                node.destroy_node()
        finally:
            rclpy.try_shutdown()
    finally:
        reader.close()
        for s, handler in previous.items():
            signal.signal(s, handler)


def _play(node, reader: BagReader, stop: threading.Event, rate: float, loops: int,
          remaps: dict[str, str], clock_rate: float, wait: float, out: TextIO,
          err: TextIO) -> int:
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock

    publishers, types = {}, {}
    for topic, info in reader.topics.items():
        if topic == "/clock":
            continue   # the player's own /clock is the one that counts
        msg_class = _message_class(info.msgtype)
        if msg_class is None:
            err.write(f"{PROG}: warning: {topic}: type {info.msgtype} unknown here; "
                      "not played\n")
            continue
        if len(info.msgtypes) > 1:
            err.write(f"{PROG}: warning: {topic}: only its {info.msgtype} messages are "
                      f"played, not those of type {', '.join(info.msgtypes[1:])}\n")
        publishers[topic] = node.create_publisher(
            msg_class, remaps.get(topic, topic), _play_qos(info.offered_qos))
        types[topic] = info.msgtype
    clock_pub = node.create_publisher(
        Clock, "/clock", QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                                    reliability=ReliabilityPolicy.RELIABLE,
                                    durability=DurabilityPolicy.VOLATILE))
    inputs = [p for t, p in publishers.items() if remaps.get(t, t) in INPUT_KINDS]
    deadline = time.monotonic() + wait
    while (not stop.is_set() and time.monotonic() < deadline
           and not all(p.get_subscription_count() for p in inputs)):
        time.sleep(0.02)
    if inputs and not all(p.get_subscription_count() for p in inputs):
        err.write(f"{PROG}: warning: no subscriber yet on some inputs after {wait:g} s; "
                  "playing anyway\n")

    def publish_clock(ns: int) -> None:
        msg = Clock()
        msg.clock.sec, msg.clock.nanosec = split_ns(ns)
        clock_pub.publish(msg)

    start_ns = reader.start_time
    passes = published = 0
    status = 0
    try:
        while not stop.is_set() and (loops == 0 or passes < loops):
            wall0 = time.monotonic()
            publish_clock(start_ns)
            for raw in reader.messages(publishers):
                if raw.msgtype != types[raw.topic]:
                    continue
                due = wall0 + (raw.timestamp - start_ns) / NS_PER_S / rate
                # /clock keeps running between messages, as with `ros2 bag play --clock`.
                while not stop.is_set():
                    left = due - time.monotonic()
                    if left <= 0.0:
                        break
                    time.sleep(min(left, 1.0 / clock_rate))
                    now = min(due, time.monotonic())
                    publish_clock(start_ns + int((now - wall0) * rate * NS_PER_S))
                if stop.is_set():
                    break
                publish_clock(raw.timestamp)
                publishers[raw.topic].publish(raw.data)
                published += 1
            passes += 1
    except BagError as exc:
        err.write(f"{PROG}: warning: {exc}; stopped there\n")
        status = 1
    # Reliable samples still in flight must reach the subscribers before we go.
    time.sleep(0.5)
    out.write(f"{PROG}: played {published} messages from {reader.path} ({passes} "
              f"pass{'es' if passes != 1 else ''}, rate {rate:g})\n")
    return status


def _message_class(msgtype: str):
    """The rclpy message class of ``pkg/msg/Name``, or None if it is not installed."""
    import importlib

    package, _, name = msgtype.partition("/msg/")
    try:
        return getattr(importlib.import_module(f"{package}.msg"), name)
    except (ImportError, AttributeError, ValueError):
        return None


def _play_qos(offered):
    """A publisher QoS from the recorded offered profiles, as ``ros2 bag play`` adapts
    them: reliable and transient local only if every recorded publisher was."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    from rosbags.interfaces import QosDurability, QosReliability

    reliable = not offered or all(q.reliability == QosReliability.RELIABLE for q in offered)
    latched = bool(offered) and all(q.durability == QosDurability.TRANSIENT_LOCAL
                                    for q in offered)
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=max([q.depth for q in offered]
                                                                  + [10]),
                      reliability=(ReliabilityPolicy.RELIABLE if reliable
                                   else ReliabilityPolicy.BEST_EFFORT),
                      durability=(DurabilityPolicy.TRANSIENT_LOCAL if latched
                                  else DurabilityPolicy.VOLATILE))


# -- command line ---------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=PROG, description="Run the anchor predictor over a rosbag2 recording: "
        "offline into a new bag (--out, --csv, --plot), or live into the ROS graph "
        "(--play).",
        epilog="Remapping: FROM:=TO renames the recorded topic FROM to TO (ros2 bag play "
               "--remap). Offline, the node's inputs are /drop_height, /speed, /soil. "
               "Exit status 0 ok, 1 an output not written or the bag broke off partway, "
               "2 usage error, unreadable bag or bad parameters.")
    parser.add_argument("bag", type=Path, help="rosbag2 bag directory (sqlite3 or mcap), "
                        "or a single .db3 / .mcap file")
    mode = parser.add_argument_group("offline")
    mode.add_argument("--out", type=Path, help="new bag for the node's outputs")
    mode.add_argument("--storage", choices=list(bags.STORAGES),
                      help="storage of OUT (default: that of BAG)")
    mode.add_argument("--force", action="store_true",
                      help="replace OUT if it is an existing bag")
    mode.add_argument("--params-file", type=Path, metavar="FILE",
                      help="ROS 2 parameter file as the node reads it (default: the "
                           "bundled config/params.yaml); node.* settings apply too")
    mode.add_argument("--csv", type=Path, metavar="PATH", help="predictions against time (and measured "
                      "against predicted speed versus depth) as CSV")
    mode.add_argument("--plot", type=Path, metavar="PATH", help="the same as a PNG figure")
    live = parser.add_argument_group("live")
    live.add_argument("--play", action="store_true",
                      help="publish into the ROS graph with /clock instead")
    live.add_argument("--rate", type=float, default=1.0, metavar="R",
                      help="playback speed factor (default 1)")
    live.add_argument("--loop", type=int, nargs="?", const=0, default=1, metavar="N",
                      help="play N times (without N: until Ctrl-C)")
    live.add_argument("--clock-rate", type=float, default=100.0, metavar="HZ",
                      help="/clock publication rate between messages (default 100 Hz)")
    live.add_argument("--wait", type=float, default=3.0, metavar="S",
                      help="wait up to S seconds for the node's subscriptions (default 3)")
    parser.add_argument("--remap", action="append", default=[], metavar="FROM:=TO",
                        help="rename a recorded topic (repeatable)")
    return parser


def _error(stream: TextIO, message: str) -> None:
    stream.write(f"{PROG}: error: {' '.join(str(message).split())}\n")


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        remaps = parse_remaps(args.remap)
    except ReplayError as exc:
        parser.error(str(exc))
    if args.play:
        offline_only = [o for o, v in (("--out", args.out), ("--csv", args.csv),
                                       ("--plot", args.plot), ("--storage", args.storage),
                                       ("--params-file", args.params_file)) if v]
        if offline_only:
            parser.error(f"{', '.join(offline_only)} go with offline replay, not --play")
        if not (args.rate > 0 and math.isfinite(args.rate)):
            parser.error(f"--rate {args.rate:g}: must be > 0")
        if args.loop < 0:
            parser.error("--loop N: N must be >= 0")
        if not args.clock_rate > 0:
            parser.error("--clock-rate must be > 0")
        try:
            return play(args.bag, rate=args.rate, loops=args.loop, remaps=remaps,
                        clock_rate=args.clock_rate, wait=args.wait)
        except BagError as exc:
            _error(sys.stderr, exc)
            return 2
    if not (args.out or args.csv or args.plot):
        parser.error("give --out OUT (and/or --csv, --plot), or --play")
    try:
        params, settings, params_path = load_config(args.params_file)
        storage = args.storage
        if args.out is not None and storage is None:
            with BagReader(args.bag) as probe:
                storage = probe.storage
        if args.out is not None:
            sink = OutputBag(args.out, storage=storage, force=args.force, custom_data={
                "anchor_replay_input": str(args.bag), "anchor_replay_parameters":
                str(params_path)})
            with sink:
                run = replay(args.bag, params, settings, remaps, sink)
        else:
            run = replay(args.bag, params, settings, remaps)
    except BagWriteError as exc:   # an output not written (disk full, ...)
        _error(sys.stderr, exc)
        return 1
    except (ParameterError, ReplayError, BagError) as exc:
        _error(sys.stderr, exc)
        return 2
    for warning in run.warnings:
        sys.stderr.write(f"{PROG}: warning: {warning}\n")
    if run.broken:
        sys.stderr.write(f"{PROG}: warning: {run.broken}; replayed what came before\n")
    print_summary(run, sys.stdout, params_path)
    sys.stdout.flush()   # the summary before the file notices on stderr
    status = 1 if run.broken else 0
    try:
        if args.out is not None:
            print(f"{PROG}: wrote {args.out} ({storage})", file=sys.stderr)
        if args.csv is not None:
            for written in write_csv(args.csv, run):
                print(f"{PROG}: wrote {written}", file=sys.stderr)
        if args.plot is not None:
            write_plot(args.plot, run)
            print(f"{PROG}: wrote {args.plot}", file=sys.stderr)
    except OSError as exc:
        _error(sys.stderr, f"cannot write {exc.filename or ''}: {exc.strerror or exc}")
        return 1
    return status


if __name__ == "__main__":
    sys.exit(main())
