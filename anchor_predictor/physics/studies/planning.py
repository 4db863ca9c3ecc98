# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Drop planning: the release height that reaches a target tip embedment.

With a stated confidence, the inverse of a prediction (docs/planning.md).

For a release at rest (or at ``start_speed``) with the tip H above the mudline, let
D_q(H) be the q-quantile of the final tip depth over the parameters' uncertainty
(``uncertainty.*``, :mod:`.band`), q = 1 - confidence: the tip ends at least D_q(H)
deep with probability ``confidence``. The plan is the smallest H with D_q(H) = target.
Without an ``uncertainty.*`` block D_q is the deterministic final depth of
:func:`.prediction.predictor.predict`, whatever the confidence.

D_q grows with H (a higher release hits faster) but levels off: the free fall tends to
the terminal speed (:meth:`.anchor.water.WaterColumn.terminal_speed`), so the deepest depth any
release reaches, D_q at the schema's height limit, is finite. A target beyond it cannot
be planned; near it each extra metre of height buys little, and the plan says how
little (``depth_per_height``).

Root finding: ``scipy.optimize.brentq`` on [0, MAX_HEIGHT_M]. With a band, the quantile
of a Sobol prefix (``COARSE_SAMPLES`` points, the same sequence) brackets the root
cheaply; the full ensemble then takes secant steps from there to within
``DEPTH_TOLERANCE_M``, a small fraction of the band's sampling error.
Units: m, m/s.
"""

from __future__ import annotations

import math
from typing import Any
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from anchor_predictor.physics.anchor.water import WaterColumn
from anchor_predictor.physics.prediction.predictor import MAX_DEPTH_M, Prediction, predict
from anchor_predictor.physics.prediction.start import MAX_HEIGHT_M, MAX_SPEED_M_S, PredictionError
from anchor_predictor.physics.schema.numbers import finite_number
from anchor_predictor.physics.schema.parameters import Parameters
from anchor_predictor.physics.soil.profile import SoilProfile
from anchor_predictor.physics.studies.band import BandPrediction, predict_band
from anchor_predictor.physics.studies.percentiles import censored_quantile

# Stop when the planned height's quantile is this close to the target (m).
DEPTH_TOLERANCE_M = 0.005
HEIGHT_TOLERANCE_M = 1e-3
# Sobol prefix that brackets the root before the full ensemble refines it.
COARSE_SAMPLES = 512
MAX_REFINEMENTS = 8
# The full ensemble checks a mudline release only when the prefix is this close (m).
MARGIN_M = 0.5


@dataclass(frozen=True)
class DropPlan:
    """
    Result of :func:`plan_drop` (SI units).

    ``drop_height`` is None when the target cannot be reached at this confidence; then
    ``max_reachable_depth`` says how deep the tip gets from the highest release the
    schema allows (MAX_HEIGHT_M), which is as deep as any release gets.
    """

    target_depth: float              # m, tip below the mudline
    confidence: float                # probability of reaching at least the target
    reachable: bool
    drop_height: float | None        # m, tip above the mudline at release
    start_speed: float               # m/s, downward at release
    impact_speed: float | None       # m/s at the mudline (P50 with a band)
    final_depth_p10: float | None    # m, at the planned height
    final_depth_p50: float | None
    final_depth_p90: float | None
    quantile_depth: float | None     # m, the (1 - confidence) quantile at the height
    max_reachable_depth: float       # m, that quantile from MAX_HEIGHT_M
    terminal_speed: float            # m/s, nominal parameters
    depth_per_height: float | None   # m of depth per m of extra height at the plan
    mudline_release_suffices: bool   # the target is reached from H = 0 already
    band: BandPrediction | None      # at the planned height (None: deterministic)
    prediction: Prediction | None    # nominal parameters, at the planned height
    evaluations: int                 # model evaluations of the root search
    # The plan's final depth (P90 with a band; the deepest reachable one without a
    # plan) lies below the site profile's last point, on its extrapolation.
    beyond_profile: bool = False
    # Releases from these heights (m, first to last) do not come to rest: the search
    # kept to the others (None: every height comes to rest).
    no_rest_heights: tuple[float, float] | None = None
    # The parameters varied (uncertainty.parameters; empty: deterministic).
    varied: tuple[str, ...] = ()

    @property
    def deterministic(self) -> bool:
        """Return True without an uncertainty.* block (a plan without a band may have one)."""
        return self.band is None and not self.varied


def _argument(name: str, value, number_rule: str, within, range_rule: str) -> float:
    """
    Return the argument ``name`` as a finite float.

    PredictionError ``name = value: number_rule`` unless it is a finite number, and
    ``name = value<range_rule>`` unless ``within(number)``.
    """
    try:
        number = finite_number(value)
    except (TypeError, ValueError):
        raise PredictionError(f"{name} = {value!r}: {number_rule}") from None
    if not within(number):
        raise PredictionError(f"{name} = {value!r}{range_rule}")
    return number


class _Quantile:
    """
    Quantile D_q(H) of the final depth from a release at H.

    q = 1 - confidence; on the full ensemble or (``coarse``) on its Sobol prefix. Bands
    are kept by height.
    """

    def __init__(self, params: Parameters, q: float, start_speed: float):
        self.params, self.q, self.start_speed = params, q, start_speed
        self.evaluations = 0
        self.banded = bool(params.uncertainty_parameters)
        self.coarse_params = params.updated({"uncertainty.samples": min(
            COARSE_SAMPLES, params.uncertainty_samples)}) if self.banded else params
        self._bands: dict[tuple[float, bool], BandPrediction] = {}
        self._depths: dict[float, float] = {}
        self.failure = ""       # the last failed prediction's error

    def band(self, height: float, coarse: bool = False) -> BandPrediction:
        key = (height, coarse)
        if key not in self._bands:
            self.evaluations += 1
            self._bands[key] = predict_band(self.coarse_params if coarse else self.params,
                                            drop_height=height, speed=self.start_speed)
        return self._bands[key]

    def of_band(self, band: BandPrediction) -> float:
        """
        Return D_q of one band (m), its failed samples ranked deepest (censored).

        A quantile among the failed samples is beyond the model's limit: taken as
        MAX_DEPTH_M, deeper than any sample that rests (docs/planning.md).
        """
        failed = ~np.isfinite(band.final_depth)
        if failed.all():
            raise PredictionError("no sample of the band comes to rest: no plan")
        if not failed.any():
            # numpy's interpolation, as before censoring: plans stay bit-identical.
            return float(np.quantile(band.final_depth, self.q))
        depth = censored_quantile(band.final_depth, failed, self.q)
        return float(MAX_DEPTH_M) if math.isnan(depth) else depth

    def __call__(self, height: float, coarse: bool = False) -> float:
        """Return D_q(height) (m); NaN where the prediction fails (no rest)."""
        if not self.banded:
            # Deterministic: the prefix is the whole (coarse changes nothing), and the
            # bracket's ends are asked for twice; each height is predicted once.
            if height not in self._depths:
                self.evaluations += 1
                try:
                    depth = predict(self.params, drop_height=height,
                                    speed=self.start_speed).final_depth
                except PredictionError as exc:
                    depth, self.failure = math.nan, str(exc)
                self._depths[height] = depth
            return self._depths[height]
        try:
            return self.of_band(self.band(height, coarse))
        except PredictionError as exc:
            self.failure = str(exc)
            return math.nan


def plan_drop(params: Parameters, target_depth: float, confidence: float = 0.5,
              start_speed: float = 0.0) -> DropPlan:
    """
    Return the smallest release height that reaches ``target_depth`` with ``confidence``.

    H is in m, tip above the mudline; the probability is over the parameters'
    uncertainty. Without ``uncertainty.*`` it is the deterministic inverse.

    Parameters
    ----------
    params : Parameters
        Site and anchor; ``uncertainty.*`` makes the plan probabilistic.
    target_depth : float
        Required final tip embedment below the mudline, m (> 0).
    confidence : float
        Probability of reaching at least the target, strictly between 0 and 1.
    start_speed : float
        Downward speed at release, m/s (0: released at rest).

    Returns
    -------
    DropPlan
        With ``reachable`` False and ``drop_height`` None when no release height
        reaches the target (the free fall is limited by the terminal speed).

    Raises
    ------
    PredictionError
        For a bad target, confidence or start speed.

    """
    target = _argument("target_depth", target_depth,
                       "must be a finite number (m, tip below the mudline)",
                       lambda d: d > 0.0, " m: must be > 0 (tip below the mudline)")
    c = _argument("confidence", confidence,
                  "must be a number strictly between 0 and 1 (e.g. 0.9 for 90 %)",
                  lambda c: 0.0 < c < 1.0, ": must be strictly between 0 and 1 "
                  "(0 and 1 ask for certainty the model cannot give)")
    u0 = _argument("start_speed", start_speed, "must be a finite number (m/s)",
                   lambda u: 0.0 <= u <= MAX_SPEED_M_S,
                   f" m/s: must be within [0, {MAX_SPEED_M_S:g}]")
    quantile = _Quantile(params, 1.0 - c, u0)
    terminal = WaterColumn.from_parameters(params).terminal_speed()
    lo, hi, no_rest = _resting_range(quantile)
    # The coarse quantile decides the bracket; the full one only where it matters.
    # D_q is monotone in H, rising below the terminal speed and falling above it
    # (a start faster than v_t slows down in the fall): the deepest is at one end.
    coarse_lo, coarse_hi = quantile(lo, True), quantile(hi, True)
    deep_at_lo = coarse_lo > coarse_hi
    deepest = quantile(lo if deep_at_lo else hi)
    extra: dict[str, Any] = {"no_rest_heights": no_rest,
                             "varied": params.uncertainty_parameters}
    if deepest < target:
        return DropPlan(target, c, False, None, u0, None, None, None, None, None, deepest,
                        terminal, None, False, None, None, quantile.evaluations,
                        beyond_profile=_beyond_profile(params, deepest), **extra)
    at_lo = (deepest if deep_at_lo else
             quantile(lo) if coarse_lo >= target - MARGIN_M else -math.inf)
    if at_lo >= target:
        height = lo
    elif not quantile.banded:
        height = brentq(lambda h: quantile(h) - target, lo, hi, xtol=HEIGHT_TOLERANCE_M)
    else:
        height = _banded_root(quantile, target, lo, hi, coarse_hi, coarse_lo)
    return _plan_at(quantile, params, target, c, u0, height, deepest, terminal,
                    at_lo >= target and height == 0.0, hi, extra)


def _resting_range(quantile: _Quantile) -> tuple[float, float, tuple | None]:
    """
    Return (lo, hi, no_rest): the heights (m) whose predictions come to rest.

    A failed prediction (no rest) is a bracket end, not an error: D_q is monotone in
    the impact speed, so the failing heights are one end of [0, MAX_HEIGHT_M]; the
    boundary is bisected (in sqrt(H), to HEIGHT_TOLERANCE_M) and ``no_rest`` is the
    failing range. PredictionError when no height comes to rest.
    """
    bottom, top = quantile(0.0, True), quantile(MAX_HEIGHT_M, True)
    if not (math.isnan(bottom) or math.isnan(top)):
        return 0.0, MAX_HEIGHT_M, None
    if math.isnan(bottom) and math.isnan(top):
        raise PredictionError(f"no release height from 0 to {MAX_HEIGHT_M:g} m comes to "
                              f"rest: no plan ({quantile.failure})")
    ok, bad = (0.0, MAX_HEIGHT_M) if math.isnan(top) else (MAX_HEIGHT_M, 0.0)
    while abs(bad - ok) > HEIGHT_TOLERANCE_M:
        mid = (0.5 * (math.sqrt(ok) + math.sqrt(bad))) ** 2
        if mid in (ok, bad):
            break
        if math.isnan(quantile(mid, True)):
            bad = mid
        else:
            ok = mid
    if math.isnan(top):
        return 0.0, ok, (bad, MAX_HEIGHT_M)
    return ok, MAX_HEIGHT_M, (0.0, bad)


def _beyond_profile(params: Parameters, depth_m: float | None) -> bool:
    """Return True when a site profile is given and ``depth_m`` lies below its last point."""
    profile = SoilProfile.from_parameters(params)
    return bool(profile.tabulated and depth_m is not None and depth_m > profile.last_depth)


def _banded_root(quantile: _Quantile, target: float, lo: float, hi: float,
                 coarse_top: float, coarse_bottom: float) -> float:
    """
    Find H in [lo, hi] (m) with D_q(H) = target on the full ensemble.

    Bracketed on the Sobol prefix, then secant steps on the full ensemble (D_q is
    smooth and monotone in H).
    """
    if coarse_bottom >= target:
        h0 = lo
    elif coarse_top <= target:
        h0 = hi
    else:
        h0 = brentq(lambda h: quantile(h, True) - target, lo, hi, xtol=0.25, rtol=1e-4)
    g0 = quantile(h0) - target
    if abs(g0) <= DEPTH_TOLERANCE_M:
        return h0
    # The secant's first slope: the coarse one, which the full one resembles.
    dh = max(0.5, 0.01 * h0)
    up = min(h0 + dh, hi)
    slope = (quantile(up, True) - quantile(max(up - dh, lo), True)) / dh
    for _ in range(MAX_REFINEMENTS):
        lo, hi = (max(lo, h0), hi) if g0 < 0.0 else (lo, min(hi, h0))
        h1 = h0 - g0 / slope if slope > 0.0 else 0.5 * (lo + hi)
        if not lo < h1 < hi:
            h1 = 0.5 * (lo + hi)
        g1 = quantile(h1) - target
        if abs(g1) <= DEPTH_TOLERANCE_M or hi - lo <= HEIGHT_TOLERANCE_M:
            return h1
        slope = (g1 - g0) / (h1 - h0) if h1 != h0 else 0.0
        h0, g0 = h1, g1
    return h0


def _plan_at(quantile: _Quantile, params: Parameters, target: float, c: float, u0: float,
             height: float, deepest: float, terminal: float,
             mudline: bool, hi: float, extra: dict[str, Any]) -> DropPlan:
    try:
        nominal = predict(params, drop_height=height, speed=u0)
    except PredictionError:
        nominal = None      # with a band: the nominal parameters alone may not rest
    band = quantile.band(height) if quantile.banded else None
    # Sensitivity: one-sided difference over 1 m (or 1 % of the height), within the
    # heights that come to rest.
    dh = max(1.0, 0.01 * height)
    if band is None:
        # Deterministic: the height was found by nominal predictions that rest.
        assert nominal is not None
        d_here, (p10, p50, p90) = nominal.final_depth, (nominal.final_depth,) * 3
        impact = nominal.impact_speed
        slope = (quantile(min(height + dh, hi)) - d_here) / dh
    else:
        d_here = quantile.of_band(band)
        p10, p50, p90 = band.final_depth_p10, band.final_depth_p50, band.final_depth_p90
        impact = band.impact_speed_p50
        slope = (quantile(min(height + dh, hi), True)
                 - quantile(height, True)) / dh
    return DropPlan(target, c, True, float(height), u0, impact, p10, p50, p90, d_here,
                    deepest, terminal, float(slope) if math.isfinite(slope) else None,
                    mudline, band, nominal, quantile.evaluations,
                    beyond_profile=_beyond_profile(params, p90), **extra)
