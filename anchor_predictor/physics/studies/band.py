# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The P10/P50/P90 band of a prediction under uncertain soil and water coefficients.

Each parameter named in ``uncertainty.parameters`` is lognormal with its nominal value as
median and the coefficient of variation of ``uncertainty.cov``: x = x_0 exp(sigma z),
sigma^2 = ln(1 + cov^2), z standard normal. The z come from ``uncertainty.samples``
scrambled Sobol points (scipy.stats.qmc, scrambled with ``uncertainty.seed``, so a seed
fixes the points and every update of the band reuses them). A sample outside a
parameter's schema range is clipped to it and counted. All samples are integrated at
once by ``integrate.vector`` on the model's tables (docs/uncertainty.md). A sample that
does not come to rest within the scalar path's limits is counted as failed and ranked
deeper (and later) than every other in the percentiles (right-censored, not dropped); a
percentile that falls among them is beyond the limit: NaN, named in ``beyond_limit``.

Sensitivity (tornado): for each varied parameter, the final depth with it at its own P10
and P90 and the others nominal. Units: m, s, m/s.
"""

from __future__ import annotations

import copy
import functools
import math
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.special import ndtri

from anchor_predictor.physics.anchor import water
from anchor_predictor.physics.anchor.water import WaterColumn
from anchor_predictor.physics.integrate import vector as ensemble_integrator
from anchor_predictor.physics.models import soil_model
from anchor_predictor.physics.prediction.predictor import MAX_DEPTH_M, MAX_TIME_S
from anchor_predictor.physics.prediction.start import PredictionError, start_state
from anchor_predictor.physics.schema.parameters import Parameters
from anchor_predictor.physics.schema.rules import has_fins
from anchor_predictor.physics.soil import rate_law
from anchor_predictor.physics.studies import speed_band
from anchor_predictor.physics.studies.model_error import ModelErrorRow, model_error_row
from anchor_predictor.physics.studies.percentiles import (PERCENTILES, beyond, beyond_data,
                                                          censored_percentiles, data_depth)
# The samples' design (Sobol normals, correlation, lognormal values in range).
from anchor_predictor.physics.studies.samples import clip, correlated_normals, lognormal
# A run's depths per sample where a watch stopped it (or for the plan's runs of a few).
from anchor_predictor.physics.studies.sample_depths import SampleDepths, sample_depths_of

GRID_POINTS = 101
# The ensemble's tolerances: looser than the scalar path's 1e-8 (which keeps the final
# depth within ~1e-6 of converged). Absolute: 1e-6 m on the depth and, on the speed,
# ATOL_SPEED times the sample's speed entering the soil (at least the rate law's reference
# speed): a fixed 1e-6 m/s made the slow-down to rest reject 28 % of all steps for an
# accuracy the final depth does not need (docs/uncertainty.md, "Speed"). 5e-6 was as
# close in final depth but let the time to rest drift to 1.1e-3 of the scalar path's.
RTOL = 1e-6
# With fins (docs/model.md C12) the samples of a layered site drifted to 1.0e-4 of the
# scalar path's final depth at 1e-6 (linear soil 2.7e-5); at 3e-7 they stay within 4e-5
# (linear 1.1e-5) for 10 % more steps. The finless band keeps 1e-6.
RTOL_FINS = 3e-7
ATOL_DEPTH = 1e-6
ATOL_SPEED = 2e-6
# The speed band is taken over the first samples only (a Sobol prefix of 2^11 points is
# itself balanced): its percentiles move by far less than the band is wide.
BAND_SAMPLES = 2048
Z10, Z90 = float(ndtri(0.1)), float(ndtri(0.9))   # standard normal quantiles


@dataclass(frozen=True)
class Tornado:
    """Final depth (m) with one parameter at its P10 / P90 value, the others nominal."""

    parameter: str
    low_value: float
    high_value: float
    depth_at_low: float
    depth_at_high: float

    @property
    def swing(self) -> float:
        """|depth at P90 - depth at P10| (m)."""
        return abs(self.depth_at_high - self.depth_at_low)


@dataclass(frozen=True)
class BandPrediction:
    """
    Result of :func:`predict_band` (SI units).

    Percentiles over all samples, a failed one ranked beyond every other (NaN where a
    percentile falls among the failed: listed in ``beyond_limit``); p10 <= p50 <= p90 of
    each quantity on its own.
    """

    final_depth: np.ndarray            # m, per sample, + its model error (NaN: failed)
    time_to_rest: np.ndarray           # s from the start state, per sample
    impact_speed: np.ndarray | None    # m/s per sample; None for a start in the soil
    final_depth_p10: float
    final_depth_p50: float
    final_depth_p90: float
    time_to_rest_p10: float
    time_to_rest_p50: float
    time_to_rest_p90: float
    impact_speed_p10: float | None
    impact_speed_p50: float | None
    impact_speed_p90: float | None
    depth_grid: np.ndarray             # m, tip depth (negative above the mudline)
    speed_p10: np.ndarray              # m/s at each grid depth (0 once at rest)
    speed_p50: np.ndarray
    speed_p90: np.ndarray
    samples: int
    failed: int
    clipped: dict                      # parameter -> samples clipped to its range
    nominal_final_depth: float         # m, every parameter at its nominal value
    tornado: tuple                     # Tornado per varied parameter, largest swing first
    beyond_limit: tuple = ()           # e.g. ("final_depth_p90", "time_to_rest_p90")
    data_depth: float = math.inf       # m, the site data's (percentiles.data_depth)
    model_error: ModelErrorRow | None = None   # its own source beside the tornado's
    beyond_data: int = 0               # samples censored there (failed included)
    compute_time: float = field(default=0.0, compare=False)  # s
    # m, per sample, with the model error: where a failed one was failed (a depth it
    # reaches), NaN for the others.
    failure_depth: np.ndarray | None = field(default=None, compare=False, repr=False)

    @property
    def spread(self) -> float:
        """P90 - P10 of the final depth (m)."""
        return self.final_depth_p90 - self.final_depth_p10

    @property
    def driver(self) -> str:
        """Return the varied parameter with the largest tornado swing."""
        return self.tornado[0].parameter


class Ensemble:
    """Samples, shared tables and per-sample weights for one parameter set (cached)."""

    def __init__(self, params: Parameters):
        names, cov = params.uncertainty_parameters, params.uncertainty_cov
        if not names:
            raise PredictionError("uncertainty.parameters is empty: no parameter to vary "
                                  "for a band")
        self.params = params
        n = params.uncertainty_samples
        z, self.model_error, self.model_factor = correlated_normals(params)
        values, self.clipped = {}, {}
        for j, name in enumerate(names):
            values[name], self.clipped[name] = clip(params, name, lognormal(
                params[name], cov[j], z[:, j]))
        # Tornado rows: parameter j at its P10 and P90, the others nominal; then nominal.
        m = len(names)
        self.tornado_values = []
        for j, name in enumerate(names):
            low, high = (float(clip(params, name, lognormal(params[name], cov[j],
                                                            np.array([q])))[0][0])
                         for q in (Z10, Z90))
            self.tornado_values.append((name, low, high))
        extra = {name: np.full(2 * m + 1, params[name]) for name in names}
        for j, (name, low, high) in enumerate(self.tornado_values):
            extra[name][2 * j], extra[name][2 * j + 1] = low, high
        self.samples = n
        all_values = {name: np.concatenate([values[name], extra[name]]) for name in names}
        self.values = values
        self._build(params, all_values, n + 2 * m + 1)

    def rows(self, rows: np.ndarray) -> "Ensemble":
        """
        Return this ensemble with the samples ``rows`` alone (no tornado rows).

        Each sample's steps are its own (``vector.integrate_soil``): it runs here as in
        the whole (``sample_bounds.run_samples``).
        """
        part = copy.copy(self)
        for name in ("density_ratio", "rate_parameter", "drag_factor", "model_error",
                     "model_factor", "strength_weights", "fin_weights"):
            value = getattr(self, name)
            if value is not None and np.ndim(value):
                setattr(part, name, np.asarray(value)[rows])
        part.samples = len(rows)
        part.tornado_values = []
        return part

    def _value(self, all_values, name, count):
        return all_values.get(name, np.full(count, float(self.params[name])))

    def _build(self, params: Parameters, v: dict, count: int) -> None:
        p = params

        def value(name):
            return self._value(v, name, count)

        # The soil model's tables and per-row weights (docs/model.md C15), one interface.
        soil = soil_model(p).ensemble(p, value, count)
        self.tables, self.fin_weights = soil.tables, soil.fin_weights
        self.density_ratio, self.strength_weights = soil.density_ratio, soil.strength_weights
        # lambda of (2.11), or the power law's beta (C20): the coefficient the law reads.
        self.rate_parameter = value(rate_law.coefficient_name(p.soil_rate_law))
        column = WaterColumn.from_parameters(p)
        self.submerged_weight = column.submerged_weight_n
        self.effective_mass = column.effective_mass_kg
        cd = value("anchor.drag_coefficient")
        # 1/2 rho_w C_D pi R^2, as water.WaterColumn (C_D covers the fins, C12).
        self.drag_factor = 0.5 * p.water_density * cd * math.pi * p.anchor_radius ** 2


@functools.lru_cache(maxsize=8)
def ensemble_for(params: Parameters) -> Ensemble:
    """Return the cached :class:`Ensemble` of a parameter set."""
    return Ensemble(params)


def run(ens: Ensemble, d0: float, u0: float, record=None, watch=None):
    """
    Run every row of the ensemble from one start state.

    Returns (final depth, time to rest, impact speed or None, soil run); the rows are the
    samples, then the tornado rows. The soil run records the step ends of the first
    ``record`` samples only (all if None); ``watch`` may stop it early
    (``vector.integrate_soil``).
    """
    count = len(ens.rate_parameter)
    impact, t_imp = impact_speeds(ens, d0, u0)
    if d0 < 0.0 and impact is not None:     # (it is, from above the mudline)
        u_soil, d_soil = impact, np.zeros(count)
    else:
        u_soil, d_soil = np.full(count, u0), np.full(count, d0)
    # s^-1 x m/s: the speed's absolute tolerance scales with the speed it starts from.
    atol_u = ATOL_SPEED * np.maximum(np.abs(u_soil), ens.tables.reference_speed)
    soil = ensemble_integrator.integrate_soil(
        ens.tables, ensemble_integrator.SampleSoil(ens.density_ratio, ens.strength_weights,
                                                   ens.rate_parameter, ens.fin_weights),
        ensemble_integrator.SoilStart(d_soil, u_soil, t_imp),
        ensemble_integrator.Limits(RTOL_FINS if has_fins(ens.params) else RTOL, ATOL_DEPTH,
                                   atol_u, t_imp + MAX_TIME_S,
                                   d_soil + MAX_DEPTH_M, record), watch)
    return soil.final_depth, soil.time_to_rest, impact, soil


def impact_speeds(ens: Ensemble, d0: float, u0: float) -> tuple[np.ndarray | None, np.ndarray]:
    """
    Return each row's speed at the mudline (m/s; None: a start in the soil) and time (s).

    The time is the fall's, 0 from the mudline or below (``sample_bounds`` ranks by it).
    """
    count = len(ens.rate_parameter)
    if d0 < 0.0:
        return water.fall_per_drag(-d0, u0, ens.submerged_weight, ens.effective_mass,
                                   ens.drag_factor)
    return (np.full(count, u0) if d0 == 0.0 else None), np.zeros(count)


def _speed_band(ens: Ensemble, soil, d0: float, u0: float, fd_ok: np.ndarray,
                band_ok: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return the depth grid (m) and the (3, grid) speed percentiles (m/s) of the band."""
    # Depth grid from the start to beyond nearly every sample's rest.
    m = len(band_ok)
    bottom = float(np.quantile(fd_ok, 0.995)) if len(fd_ok) else max(d0, 0.0) + 1.0
    grid = np.linspace(d0, max(bottom, d0 + 1e-3), GRID_POINTS)
    speeds = speed_band.speed_on_grid(soil.points, m, grid)
    if d0 < 0.0:
        above = grid < 0.0
        speeds[:, above] = water.speed_per_drag(grid[above][None, :] - d0, u0,
                                                ens.submerged_weight, ens.effective_mass,
                                                ens.drag_factor[:m, None])
    band = np.percentile(speeds[band_ok], PERCENTILES, axis=0) if band_ok.any() else \
        np.full((3, GRID_POINTS), np.nan)
    return grid, band


def predict_band(params: Parameters, *, impact_speed: float | None = None,
                 drop_height: float | None = None, tip_depth: float | None = None,
                 speed: float | None = None) -> BandPrediction:
    """
    Return the P10/P50/P90 band from one start state (keywords as ``prediction.predict``).

    Needs ``uncertainty.parameters`` non-empty; the samples and tables are built once
    per parameter set and reused by later calls.

    Parameters
    ----------
    params : Parameters
        Site and anchor with an ``uncertainty.*`` block (docs/uncertainty.md).
    impact_speed : float, optional
        m/s, downward: the tip touches the mudline at this speed.
    drop_height : float, optional
        m, tip above the mudline (with ``speed``, m/s downward; default at rest).
    tip_depth : float, optional
        m, tip below the mudline: a state in the soil (with ``speed``).
    speed : float, optional
        m/s, downward, with ``drop_height`` or ``tip_depth``.

    Returns
    -------
    BandPrediction
        Final depth and time to rest of every sample (NaN where one failed), their
        P10/P50/P90 (m, s), impact-speed percentiles above the mudline (m/s), the speed
        band on a depth grid (m, m/s), failed and clipped counts, the tornado.

    Raises
    ------
    PredictionError
        For a bad start state or an empty ``uncertainty.parameters``.

    References
    ----------
    Sharma (2019), J. Fluid Mech. Rapids, equations (2.1) and (2.15), read as
    docs/model.md; the sampling and the ensemble integrator in docs/uncertainty.md.

    """
    return _band(params, *start_state(impact_speed, drop_height, tip_depth, speed))


def _band(params: Parameters, d0: float, u0: float, watch=None):
    """Return predict_band's result from (d0, u0), or a SampleDepths if ``watch`` stops it."""
    start = time.perf_counter()
    ens = ensemble_for(params)
    n = ens.samples
    m = min(n, BAND_SAMPLES)
    error, factor = ens.model_error, ens.model_factor

    def soil_watch(final_d, failed, ids, depths):
        rows = ids < n
        return watch(final_d[:n] * factor + error, failed[:n], ids[rows],
                     depths[rows] * factor[ids[rows]] + error[ids[rows]])

    with np.errstate(over="ignore", invalid="ignore"):
        final, t_rest, impact, soil = run(ens, d0, u0, record=m,
                                          watch=None if watch is None else soil_watch)
    if soil.moving is not None:
        return sample_depths_of(soil, final, t_rest, impact, factor, error, n)
    ok = ~soil.failed[:n]
    fd, tr = final[:n], t_rest[:n]
    fd_ok = fd[ok]
    # The model's own discrepancy, on the final depth only (docs/uncertainty.md).
    fd = fd * factor + error
    limit = data_depth(params)   # beyond the site data: censored (issue 32 item 5)
    censored = beyond_data(fd, ~ok, limit)
    p_d, p_t = censored_percentiles(fd, censored), censored_percentiles(tr, ~ok)
    # The fall through the water has a closed form: every sample has its impact speed.
    p_i = censored_percentiles(impact[:n], np.zeros(n, bool)) if impact is not None \
        else (None,) * 3
    grid, band = _speed_band(ens, soil, d0, u0, fd_ok, ok[:m])
    rows = final[n:]
    tornado = sorted((Tornado(name, low, high, float(rows[2 * j]), float(rows[2 * j + 1]))
                      for j, (name, low, high) in enumerate(ens.tornado_values)),
                     key=lambda t: -t.swing if math.isfinite(t.swing) else 0.0)
    return BandPrediction(
        final_depth=fd, time_to_rest=tr, impact_speed=None if impact is None else impact[:n],
        final_depth_p10=p_d[0], final_depth_p50=p_d[1], final_depth_p90=p_d[2],
        time_to_rest_p10=p_t[0], time_to_rest_p50=p_t[1], time_to_rest_p90=p_t[2],
        impact_speed_p10=p_i[0], impact_speed_p50=p_i[1], impact_speed_p90=p_i[2],
        depth_grid=grid, speed_p10=band[0], speed_p50=band[1], speed_p90=band[2],
        samples=n, failed=int(np.count_nonzero(~ok)), clipped=dict(ens.clipped),
        failure_depth=soil.failure_depth[:n] * factor + error,
        nominal_final_depth=float(rows[-1]), tornado=tuple(tornado),
        model_error=model_error_row(params, float(rows[-1])),
        beyond_limit=beyond("final_depth", p_d) + beyond("time_to_rest", p_t),
        data_depth=limit, beyond_data=int(np.count_nonzero(censored)) if limit < math.inf
        else 0,
        compute_time=time.perf_counter() - start)


def band_or_depths(params: Parameters, *, drop_height: float, speed: float = 0.0,
                   watch=None) -> BandPrediction | SampleDepths:
    """
    Return :func:`predict_band` from a release, or the samples' depths if ``watch`` stops it.

    ``watch(final_depth, failed, moving, moving_depth)`` (arrays over the samples, as
    :class:`SampleDepths`: the final depths with the model error, NaN where not done)
    is called every few steps and may stop the run early by returning True; then the
    result is a :class:`SampleDepths`, whose finished samples are exactly the band's.
    A run it does not stop gives the band itself, bit for bit.
    """
    d0, u0 = start_state(None, drop_height, None, speed)
    return _band(params, d0, u0, watch)


def final_depths(params: Parameters, values: dict, *, impact_speed: float | None = None,
                 drop_height: float | None = None, tip_depth: float | None = None,
                 speed: float | None = None) -> np.ndarray:
    """
    Return the final depth (m) of each row of ``values`` from one start state.

    ``values`` maps names of ``UNCERTAINTY_VARIABLE`` to equal-length arrays (the other
    parameters as ``params``); the rows are integrated at once by the ensemble
    integrator, as the band's samples are (docs/uncertainty.md): a vectorised
    ``prediction.predict``, NaN where a row does not come to rest. Start keywords as
    :func:`predict_band`.
    """
    d0, u0 = start_state(impact_speed, drop_height, tip_depth, speed)
    rows = {name: np.asarray(v, float) for name, v in values.items()}
    ens = Ensemble.__new__(Ensemble)
    ens.params = params
    ens._build(params, rows, len(next(iter(rows.values()))))
    with np.errstate(over="ignore", invalid="ignore"):
        final, _, _, soil = run(ens, d0, u0, record=0)
    return np.where(soil.failed, np.nan, final)
