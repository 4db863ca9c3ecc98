# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
One drop's residuals at a parameter set: measured minus predicted (see :mod:`.fit`).

:func:`compare` keeps the prediction and the slopes du/dd the error model needs;
:func:`misfit`, what the solver evaluates, the same residuals alone.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from anchor_predictor.physics.prediction.predictor import Motion, Prediction, predict, predictor
from anchor_predictor.physics.schema.parameters import Parameters

from .records import DropRecord

# Profile resolution of the predictions compared with the measurements.
SAMPLES, WATER_SAMPLES = 801, 401


@dataclass
class DropFit:
    """One drop's comparison at a parameter set (arrays like the record's)."""

    name: str
    measured_final_depth: float | None
    predicted_final_depth: float
    predicted_impact_speed: float | None
    water_residual: np.ndarray      # m/s, measured - predicted
    impact_residual: float | None   # m/s
    soil_residual: np.ndarray       # m/s
    water_slope: np.ndarray         # 1/s, du/dd of the prediction at the points
    impact_slope: float | None
    soil_slope: np.ndarray
    prediction: object = field(repr=False, default=None)

    @property
    def final_residual(self) -> float | None:
        if self.measured_final_depth is None:
            return None
        return self.measured_final_depth - self.predicted_final_depth

    @property
    def path_residual(self) -> np.ndarray:
        """Speed residuals along the path: water, impact, soil (the whitening order)."""
        impact = [] if self.impact_residual is None else [self.impact_residual]
        return np.concatenate([self.water_residual, impact, self.soil_residual])

    def summary(self) -> dict:
        def rms(a):
            return float(np.sqrt(np.mean(a ** 2))) if a.size else None
        return {"name": self.name, "measured_final_depth_m": self.measured_final_depth,
                "predicted_final_depth_m": self.predicted_final_depth,
                "final_depth_residual_m": self.final_residual,
                "predicted_impact_speed_m_s": self.predicted_impact_speed,
                "impact_speed_residual_m_s": self.impact_residual,
                "water_speed_rms_residual_m_s": rms(self.water_residual),
                "soil_speed_rms_residual_m_s": rms(self.soil_residual),
                "water_points": int(self.water_residual.size),
                "soil_points": int(self.soil_residual.size),
                "water_speed_residuals_m_s": [float(v) for v in self.water_residual],
                "soil_speed_residuals_m_s": [float(v) for v in self.soil_residual]}


def _slope(prof, mask, depths, right=0.0):
    """du/dd = a / u of the profile part ``mask`` at ``depths`` (1/s)."""
    u = prof.speed[mask]
    slope = prof.acceleration[mask] / np.maximum(u, 1e-3)
    return np.interp(depths, prof.depth[mask], slope, right=right)


def _residuals(record: DropRecord, motion: Motion):
    """Return the (water, impact, soil) residuals of ``record`` against ``motion``."""
    water_res = soil_res = np.empty(0)
    if record.water_height.size:
        # Depth grows with time in the water: interpolate speed in depth.
        water_res = record.water_speed - np.interp(-record.water_height, motion.water_depth,
                                                   motion.water_speed)
    impact_res = None
    if record.measured_impact_speed is not None and motion.impact_speed is not None:
        impact_res = record.measured_impact_speed - motion.impact_speed
    if record.soil_depth.size:
        soil_res = record.soil_speed - np.interp(record.soil_depth, motion.soil_depth,
                                                 motion.soil_speed, right=0.0)
    return water_res, impact_res, soil_res


@functools.lru_cache(maxsize=64)
def _prediction(params: Parameters, start: tuple) -> Prediction:
    """
    Return the prediction compared with the drops from ``start`` (its keyword items).

    Cached: every fit and refit on the same drops asks for the site's (before, and the
    first pass's whitening), a leave-one-out once per held-out drop.
    """
    return predict(params, samples=SAMPLES, water_samples=WATER_SAMPLES, **dict(start))


def compare(params: Parameters, record: DropRecord) -> DropFit:
    """Compare the model on ``params`` with one record (PredictionError if it cannot)."""
    pred = _prediction(params, tuple(sorted(record.start.items())))
    prof = pred.profile
    soil = prof.phase == "soil"
    water = ~soil
    water_res, impact_res, soil_res = _residuals(record, Motion(
        pred.final_depth, pred.impact_speed, prof.depth[water], prof.speed[water],
        prof.depth[soil], prof.speed[soil]))
    water_slope = soil_slope = np.empty(0)
    impact_slope = None
    if record.water_height.size:
        water_slope = _slope(prof, water, -record.water_height)
    if impact_res is not None:
        impact_slope = float(_slope(prof, soil, 0.0))
    if record.soil_depth.size:
        soil_slope = _slope(prof, soil, record.soil_depth, right=-1e3)
    return DropFit(record.name, record.final_depth, pred.final_depth, pred.impact_speed,
                   water_res, impact_res, soil_res, water_slope, impact_slope, soil_slope,
                   pred)


def misfit(params: Parameters, record: DropRecord) -> DropFit:
    """
    Return :func:`compare`'s residuals alone: no slopes, no prediction kept.

    The same numbers, at a fraction of the cost (what a solver's evaluation needs):
    the speeds on the same grid without the forces, and for a record of a surveyed
    embedment alone (a --table row) the final state without any grid.
    """
    path = bool(record.water_height.size or record.soil_depth.size)
    motion = predictor(params).motion(samples=SAMPLES if path else None,
                                      water_samples=WATER_SAMPLES, **record.start)
    water_res, impact_res, soil_res = _residuals(record, motion)
    empty = np.empty(0)
    return DropFit(record.name, record.final_depth, motion.final_depth, motion.impact_speed,
                   water_res, impact_res, soil_res, empty, None, empty)
