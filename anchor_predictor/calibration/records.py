# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
What one installation measured, in the form the calibration compares with the model.

A :class:`DropRecord` is one drop: how it started (released at rest ``drop_height`` m
above the mudline, or touching the mudline at ``impact_speed`` m/s), and what was
measured: the surveyed final tip embedment (m, optional), the downward speed against
the height above the mudline during the free fall, the speed at the mudline, and the
downward speed against the dead-reckoned tip depth in the soil. All SI, depth positive
down, speed downward.

Two sources:

* :func:`read_table` reads a CSV of final depths with impact speeds or drop heights
  (header ``impact_speed_m_s,final_depth_m`` or ``drop_height_m,final_depth_m``, an
  optional ``name`` column);
* :func:`record_from_bag` replays a rosbag2 recording through the node's own tracker
  (:func:`anchor_predictor.replay.replay`) and takes the accepted heights and speeds and
  the tracker's dead reckoning below the mudline (:func:`anchor_predictor.replay.soil_series`).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence, cast

import numpy as np

from anchor_predictor.physics.schema.parameters import Parameters

# Release detection in a recording: the fall starts at the first accepted speed sample
# faster than FALL_SPEED downward; the release is the last sample before it slower than
# REST_SPEED (the hanging anchor only heaves). The release height is the mean of the
# altimeter readings in the RELEASE_WINDOW s up to the release (averages the noise).
FALL_SPEED = 1.0        # m/s
REST_SPEED = 0.3        # m/s
RELEASE_WINDOW = 1.0    # s
# Water-phase points used: heights at least WATER_SKIP m below the release height (the
# first metres carry the release-height error and no drag information) and above 0.
WATER_SKIP = 1.0        # m
# Soil points used: measured downward speed at least MIN_SOIL_SPEED. Nearer rest the
# speed-depth curve is so steep that the few centimetres of dead-reckoning error are no
# longer a small, linear change of the compared speed (and the final depth is surveyed).
MIN_SOIL_SPEED = 5.0    # m/s
# A surveyed tip embedment deeper than this many anchor lengths is not a measurement in
# metres: a free-fall anchor embeds a few lengths (about 1.5 to 3 in soft clay), and a
# survey in cm or mm read as metres lies 100 or 1000 times deeper.
MAX_EMBEDMENT_LENGTHS = 10.0


class RecordError(ValueError):
    """A table or a recording the calibration cannot use (one-line message)."""


@dataclass(frozen=True)
class DropRecord:
    """One installation's start and measurements (see the module doc; SI units)."""

    name: str
    drop_height: float | None = None        # m, released at rest this far above
    impact_speed: float | None = None       # m/s, start at the mudline (tables)
    final_depth: float | None = None        # m, surveyed tip embedment
    water_height: np.ndarray = field(default_factory=lambda: np.empty(0))  # m above
    water_speed: np.ndarray = field(default_factory=lambda: np.empty(0))   # m/s down
    measured_impact_speed: float | None = None  # m/s at the mudline (recordings)
    soil_depth: np.ndarray = field(default_factory=lambda: np.empty(0))    # m, dead-reckoned
    soil_speed: np.ndarray = field(default_factory=lambda: np.empty(0))    # m/s down
    # Instants (s since the release) of the points, for the error model: the water
    # points, the soil points, the impact, and the altimeter reading the dead reckoning
    # starts from.
    water_time: np.ndarray = field(default_factory=lambda: np.empty(0))
    soil_time: np.ndarray = field(default_factory=lambda: np.empty(0))
    impact_time: float | None = None
    reckon_start: float | None = None

    def __post_init__(self):
        if (self.drop_height is None) == (self.impact_speed is None):
            raise RecordError(f"{self.name}: give exactly one of drop_height and "
                              "impact_speed")
        for arrays in (("water_height", "water_speed"), ("soil_depth", "soil_speed")):
            if getattr(self, arrays[0]).shape != getattr(self, arrays[1]).shape:
                raise RecordError(f"{self.name}: {arrays[0]} and {arrays[1]} differ in "
                                  "length")

    @property
    def start(self) -> dict[str, float]:
        """Return the keyword arguments of ``predict`` for this drop's start state."""
        if self.drop_height is not None:
            return {"drop_height": self.drop_height}
        return {"impact_speed": cast(float, self.impact_speed)}   # one of the two is given

    @property
    def count(self) -> int:
        """Count the measurements (residuals) the record gives."""
        return (int(self.final_depth is not None) + self.water_height.size
                + int(self.measured_impact_speed is not None) + self.soil_depth.size)


def _number(text: str, where: str, column: str, positive: bool) -> float:
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise RecordError(f"{where}: {column} = {text!r}: must be a number") from None
    if not math.isfinite(value) or value < 0.0 or (positive and value == 0.0):
        raise RecordError(f"{where}: {column} = {text!r}: must be a finite number "
                          f"{'> 0' if positive else '>= 0'}")
    return value


def read_table(path: str | Path) -> list[DropRecord]:
    """
    Read drops from a CSV table.

    Columns: ``final_depth_m`` with ``impact_speed_m_s`` or ``drop_height_m`` (one of them, unit
    in the header), optional ``name``.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise RecordError(f"{path}: cannot read the table ({exc.strerror})") from None
    reader = csv.DictReader(text.splitlines())
    columns = [c.strip() for c in (reader.fieldnames or [])]
    starts = [c for c in ("impact_speed_m_s", "drop_height_m") if c in columns]
    if "final_depth_m" not in columns or len(starts) != 1:
        raise RecordError(f"{path}: header {','.join(columns) or '(none)'}: must have "
                          "final_depth_m and one of impact_speed_m_s, drop_height_m")
    start = starts[0]
    known = {"name", "final_depth_m", start}
    extra = [c for c in columns if c not in known]
    if extra:
        raise RecordError(f"{path}: unknown column {extra[0]!r} (known: "
                          f"{', '.join(sorted(known))})")
    records = []
    for number, row in enumerate(reader, start=2):
        row = {k.strip(): (v or "").strip() for k, v in row.items() if k is not None}
        if not any(row.values()):
            continue
        where = f"{path}: line {number}"
        name = row.get("name") or f"{path.stem}:{number}"
        value = _number(row.get(start, ""), where, start, positive=start == "impact_speed_m_s")
        depth = _number(row.get("final_depth_m", ""), where, "final_depth_m", positive=True)
        impact = start == "impact_speed_m_s"
        records.append(DropRecord(name, drop_height=None if impact else value,
                                  impact_speed=value if impact else None, final_depth=depth))
    if not records:
        raise RecordError(f"{path}: no drops in the table")
    return records


def check_embedments(records: Sequence[DropRecord], params: Parameters) -> None:
    """
    Raise RecordError for a surveyed embedment beyond the anchor's physical bound.

    The bound is MAX_EMBEDMENT_LENGTHS anchor lengths (``anchor.length``); the message
    says the value and the bound in metres, and what the value would be in cm and mm.
    """
    bound = MAX_EMBEDMENT_LENGTHS * params.anchor_length
    for record in records:
        depth = record.final_depth
        if depth is not None and depth > bound:
            raise RecordError(
                f"{record.name}: surveyed embedment {depth:g} m is beyond the physical "
                f"bound of {bound:g} m ({MAX_EMBEDMENT_LENGTHS:g} anchor lengths of "
                f"{params.anchor_length:g} m; a free-fall anchor embeds about 1.5 to 3): "
                f"embedments are in metres (in cm it would be {depth / 100:g} m, in mm "
                f"{depth / 1000:g} m)")


def parse_drop_argument(text: str) -> tuple[Path, float | None]:
    """``BAG`` or ``BAG=EMBEDMENT_M`` (the surveyed final tip embedment, m > 0)."""
    bag, sep, embedment = text.rpartition("=")
    if not sep:
        return Path(text), None
    return Path(bag), _number(embedment, f"--drop {text}", "EMBEDMENT_M", positive=True)


def _release(stamps: np.ndarray, down: np.ndarray, name: str) -> int:
    """Stamp (ns) of the release: see FALL_SPEED / REST_SPEED."""
    falling = np.flatnonzero(down > FALL_SPEED)
    if falling.size == 0:
        raise RecordError(f"{name}: no fall in the recording (no downward speed above "
                          f"{FALL_SPEED:g} m/s)")
    resting = np.flatnonzero(down[: falling[0]] < REST_SPEED)
    if resting.size == 0:
        raise RecordError(f"{name}: the recording starts during the fall (no speed "
                          f"below {REST_SPEED:g} m/s before it): the release height is "
                          "not measured")
    return int(stamps[resting[-1]])


def record_from_run(run, name: str, final_depth: float | None = None,
                    min_soil_speed: float = MIN_SOIL_SPEED) -> DropRecord:
    """
    Build a :class:`DropRecord` from a replay run.

    The run is a :class:`~anchor_predictor.replay.ReplayRun`; the record holds its accepted heights
    and speeds, and the tracker's dead reckoning in the soil.
    """
    from anchor_predictor.replay import measured_soil  # replay layer, no rclpy

    if len(run.speeds) < 2 or not run.heights:
        raise RecordError(f"{name}: the tracker accepted {len(run.heights)} heights and "
                          f"{len(run.speeds)} speeds: too few to calibrate from")
    v_stamps = np.array([s for s, _ in run.speeds], dtype=np.int64)
    down = -np.array([v for _, v in run.speeds])
    h_stamps = np.array([s for s, _ in run.heights], dtype=np.int64)
    heights = np.array([h for _, h in run.heights])
    t_release = _release(v_stamps, down, name)
    window = (h_stamps <= t_release) & (h_stamps >= t_release - RELEASE_WINDOW * 1e9)
    if not window.any():
        raise RecordError(f"{name}: no altimeter reading within {RELEASE_WINDOW:g} s "
                          "before the release: the release height is not measured")
    release_height = float(heights[window].mean())
    falling = (h_stamps > t_release) & (heights > 0.0) & \
        (heights < release_height - WATER_SKIP)
    # The speed at each height's instant, interpolated in the accepted speeds.
    water_speed = np.interp(h_stamps[falling].astype(float), v_stamps.astype(float), down)
    series = measured_soil(run)
    soil_depth = soil_speed = soil_time = np.empty(0)
    impact = impact_time = reckon_start = None
    if series is not None:
        keep = series.measured_speed_m_s >= min_soil_speed
        soil_depth, soil_speed = series.depth_m[keep], series.measured_speed_m_s[keep]
        # The series' instants are stamps since the bag's start.
        soil_time = (series.time_s[keep] * 1e9 + run.start_ns - t_release) / 1e9
        impact = float(series.mudline_speed_m_s)
        above = h_stamps[heights > 0.0]
        reckon_start = (int(above[-1]) - t_release) / 1e9
        impact_time = float(soil_time[0]) if soil_time.size else reckon_start
    return DropRecord(name, drop_height=release_height, final_depth=final_depth,
                      water_height=heights[falling], water_speed=water_speed,
                      measured_impact_speed=impact, soil_depth=soil_depth,
                      soil_speed=soil_speed,
                      water_time=(h_stamps[falling] - t_release) / 1e9,
                      soil_time=soil_time, impact_time=impact_time,
                      reckon_start=reckon_start)


def record_from_bag(bag: str | Path, params: Parameters, settings=None,
                    final_depth: float | None = None,
                    min_soil_speed: float = MIN_SOIL_SPEED) -> DropRecord:
    """
    Replay ``bag`` through the node's tracker and return its record.

    Offline, on ``params``; the record is a :class:`DropRecord`. Raises RecordError if the bag
    holds no usable drop.
    """
    from anchor_predictor.replay import ReplayError, replay
    from anchor_predictor.bags import BagError

    try:
        # A record needs the tracker's states only: no prediction (nor band) from them.
        run = replay(bag, params, settings, predictions=False)
    except (BagError, ReplayError) as exc:
        # A BagError names the bag already (and so does "nothing to predict from").
        text = str(exc)
        raise RecordError(text if text.startswith(f"{bag}:") else f"{bag}: {text}") \
            from None
    if run.broken:
        raise RecordError(f"{bag}: the recording breaks off ({run.broken})")
    return record_from_run(run, Path(bag).name, final_depth, min_soil_speed)
