# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
What a recording measured after impact, beside the prediction.

Downward speed against dead-reckoned tip depth, beside the prediction made from the last
state above the mudline (the paper's Figure 4a view).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import numpy as np

from anchor_predictor.physics.prediction.predictor import Prediction
from anchor_predictor.stamps import NS_PER_S
from anchor_predictor.tracking import Sample, Settings, dead_reckon

from .offline import Record, ReplayRun


@dataclass(frozen=True)
class SoilSeries:
    """
    Measured downward speed against tip depth after impact, with the prediction.

    Figure 4a of the paper; the prediction is the one made from the last state above the
    mudline.

    The tip depth is not measured in the soil: it is the integral of the measured
    downward speed from the last altimeter reading above the mudline, where the depth
    is minus that height, by the tracker's rule (tracking.dead_reckon). The series runs from
    the first sample at or below the mudline to the first one at rest (downward speed <= 0).
    """

    time_s: np.ndarray            # since the bag's start
    depth_m: np.ndarray
    measured_speed_m_s: np.ndarray
    predicted_speed_m_s: np.ndarray   # the prediction's speed at the same depths
    prediction: Record                # made from the last state above the mudline
    mudline_speed_m_s: float          # measured, interpolated where the depth is 0


@dataclass(frozen=True)
class MeasuredSoil:
    """The measured half of a :class:`SoilSeries` (its fields of the same names)."""

    time_s: np.ndarray
    depth_m: np.ndarray
    measured_speed_m_s: np.ndarray
    mudline_speed_m_s: float


def measured_soil(run: ReplayRun) -> MeasuredSoil | None:
    """
    Return the measured speed after impact against dead-reckoned depth, or None.

    None when the recording holds none. No prediction needed: what a calibration record
    takes from a replay that predicted nothing.
    """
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
    sel = slice(first, last + 1)
    # The depth grows with time until rest, so it can be interpolated in.
    at_mudline = float(np.interp(0.0, depth[: first + 1], u[: first + 1])) if first else \
        float(u[first])
    return MeasuredSoil((t[sel] - run.start_ns) / NS_PER_S, depth[sel], u[sel], at_mudline)


def soil_series(run: ReplayRun) -> SoilSeries | None:
    """Return the measured speed after impact, or None when the recording holds none."""
    measured = measured_soil(run)
    if measured is None:
        return None
    made_above = [r for r in run.predictions
                  if r.request.drop_height is not None and r.request.drop_height > 0.0]
    if not made_above:
        return None
    pred = made_above[-1]
    prof = cast(Prediction, pred.prediction).profile   # one of run.predictions
    soil = prof.depth >= 0.0
    # Past the predicted rest the prediction's speed is 0.
    predicted = np.interp(measured.depth_m, prof.depth[soil], prof.speed[soil], right=0.0)
    return SoilSeries(measured.time_s, measured.depth_m, measured.measured_speed_m_s,
                      predicted, pred, measured.mudline_speed_m_s)
