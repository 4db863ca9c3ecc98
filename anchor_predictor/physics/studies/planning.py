# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Drop planning: the release height that reaches a target tip, top or padeye embedment.

With a stated confidence, the inverse of a prediction (docs/planning.md).

For a release at rest (or at ``start_speed``) with the tip H above the mudline, let
D_q(H) be the q-quantile of the final tip depth over the parameters' uncertainty
(``uncertainty.*``, :mod:`.band`), q = 1 - confidence: the tip ends at least D_q(H)
deep with probability ``confidence``. The plan is the smallest H with D_q(H) = target.
Without an ``uncertainty.*`` block D_q is the deterministic final depth of
:func:`.prediction.predictor.predict`, whatever the confidence. A target stated for the
anchor's top or padeye (``target_point``) is the depth of that point: D_q is then the
quantile of each sample's tip depth less the point's distance from the tip
(``anchor.embedment.point_offset_m``), and everything below reads "point" for "tip".

D_q grows with H (a higher release hits faster) but levels off: the free fall tends to
the terminal speed (:meth:`.anchor.water.WaterColumn.terminal_speed`), so the deepest depth any
release reaches, D_q at the schema's height limit, is finite. A target beyond it cannot
be planned; near it each extra metre of height buys little, and the plan says how
little (``depth_per_height``).

Root finding (:mod:`.height_search`): ``scipy.optimize.brentq`` on [0, MAX_HEIGHT_M].
With a band, the plan is a height whose full-ensemble D_q lies from the target to
``DEPTH_TOLERANCE_M`` beyond it (a small fraction of the band's sampling error), found
in sqrt(H) from guesses on a Sobol prefix (``quantile.COARSE_SAMPLES`` points, the same
sequence) shifted by their offset from the full ensemble, then Illinois false-position
steps on the full ensemble's bracket (:func:`.height_search.banded_root`). D_q itself
is ``quantile.DepthQuantile``, whose runs stop once what the search needs of them is
certain (docs/planning.md, "Root finding"). Units: m, m/s.
"""

from __future__ import annotations

import math
from typing import Any
from dataclasses import dataclass

from scipy.optimize import brentq

from anchor_predictor.physics.anchor.embedment import point_offset_m
from anchor_predictor.physics.anchor.water import WaterColumn
from anchor_predictor.physics.prediction.predictor import Prediction, predict
from anchor_predictor.physics.prediction.start import MAX_SPEED_M_S, PredictionError
from anchor_predictor.physics.schema.numbers import finite_number
from anchor_predictor.physics.schema.parameters import Parameters
from anchor_predictor.physics.schema.specs import ParameterError
from anchor_predictor.physics.soil.profile import SoilProfile
from anchor_predictor.physics.studies.band import BandPrediction
from anchor_predictor.physics.studies.height_search import (DEPTH_TOLERANCE_M,
                                                            HEIGHT_TOLERANCE_M, banded_root,
                                                            deeper, resting_range)
from anchor_predictor.physics.studies.percentiles import data_depth
from anchor_predictor.physics.studies.quantile import DepthQuantile

# The full ensemble checks a mudline release only when the prefix is this close (m).
MARGIN_M = 0.5


@dataclass(frozen=True)
class DropPlan:
    """
    Result of :func:`plan_drop` (SI units).

    ``drop_height`` is None when the target cannot be reached at this confidence; then
    ``max_reachable_depth`` says how deep the tip gets from the highest release the
    schema allows (MAX_HEIGHT_M), which is as deep as any release gets. The target,
    ``quantile_depth`` and ``max_reachable_depth`` are of ``target_point``; the final
    depths P10..P90 are the tip's.
    """

    target_depth: float              # m, the target point below the mudline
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
    # The point the target is for (anchor.embedment.POINTS) and its distance from the
    # tip (m, nominal parameters).
    target_point: str = "tip"
    target_offset: float = 0.0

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


def _arguments(params: Parameters, target_point: str, target_depth, confidence,
               start_speed) -> tuple[float, float, float, float]:
    """Return plan_drop's checked (offset m, target m, confidence, start speed m/s)."""
    try:
        offset = point_offset_m(params, target_point)
    except ParameterError as exc:
        raise PredictionError(str(exc)) from None
    target = _argument("target_depth", target_depth,
                       f"must be a finite number (m, {target_point} below the mudline)",
                       lambda d: d > 0.0, f" m: must be > 0 ({target_point} below the "
                       "mudline)")
    c = _argument("confidence", confidence,
                  "must be a number strictly between 0 and 1 (e.g. 0.9 for 90 %)",
                  lambda c: 0.0 < c < 1.0, ": must be strictly between 0 and 1 "
                  "(0 and 1 ask for certainty the model cannot give)")
    u0 = _argument("start_speed", start_speed, "must be a finite number (m/s)",
                   lambda u: 0.0 <= u <= MAX_SPEED_M_S,
                   f" m/s: must be within [0, {MAX_SPEED_M_S:g}]")
    return offset, target, c, u0


def plan_drop(params: Parameters, target_depth: float, confidence: float = 0.5,
              start_speed: float = 0.0, progress=None, target_point: str = "tip"
              ) -> DropPlan:
    """
    Return the smallest release height that reaches ``target_depth`` with ``confidence``.

    H is in m, tip above the mudline; the probability is over the parameters'
    uncertainty. Without ``uncertainty.*`` it is the deterministic inverse.

    Parameters
    ----------
    params : Parameters
        Site and anchor; ``uncertainty.*`` makes the plan probabilistic.
    target_depth : float
        Required final embedment of ``target_point`` below the mudline, m (> 0).
    confidence : float
        Probability of reaching at least the target, strictly between 0 and 1.
    start_speed : float
        Downward speed at release, m/s (0: released at rest).
    progress : callable, optional
        Called as ``progress(what, height, evaluations)`` before each evaluation of the
        search (``what``: "coarse", "full" or "band"; height in m), e.g. to show that a
        long plan is under way.
    target_point : str
        The point of the anchor the target is for: "tip" (default), "top"
        (``anchor.length`` above the tip) or "padeye" (``anchor.padeye_offset``, which
        must then be given).

    Returns
    -------
    DropPlan
        With ``reachable`` False and ``drop_height`` None when no release height
        reaches the target (the free fall is limited by the terminal speed).

    Raises
    ------
    PredictionError
        For a bad target (depth or point), confidence or start speed.

    """
    offset, target, c, u0 = _arguments(params, target_point, target_depth, confidence,
                                       start_speed)
    _check_site_data(params, target, offset)
    quantile = DepthQuantile(params, 1.0 - c, u0, target, progress, offset,
                             DEPTH_TOLERANCE_M)
    terminal = WaterColumn.from_parameters(params).terminal_speed()
    lo, hi, no_rest = resting_range(quantile)
    # The coarse quantile decides the bracket; the full one only where it matters.
    # D_q is monotone in H, rising below the terminal speed and falling above it
    # (a start faster than v_t slows down in the fall): the deepest is at one end.
    deep_at_lo = deeper(quantile, lo, hi)
    deepest = quantile(lo if deep_at_lo else hi, exact=True)
    extra: dict[str, Any] = {"no_rest_heights": no_rest,
                             "varied": params.uncertainty_parameters,
                             "target_point": target_point, "target_offset": offset}
    if deepest < target:
        return DropPlan(target, c, False, None, u0, None, None, None, None, None, deepest,
                        terminal, None, False, None, None, quantile.evaluations,
                        beyond_profile=_beyond_profile(params, deepest + offset), **extra)
    at_lo = (deepest if deep_at_lo else _depth_at_lo(quantile, lo, target))
    if at_lo >= target:
        height = lo
    elif not quantile.banded:
        height = brentq(lambda h: quantile(h) - target, lo, hi, xtol=HEIGHT_TOLERANCE_M)
    else:
        height = banded_root(quantile, target, lo, hi, deepest)
    mudline = height == 0.0 and (at_lo >= target or quantile(0.0) >= target)
    return _plan_at(quantile, params, target, c, u0, height, deepest, terminal,
                    mudline, hi, extra)


def _depth_at_lo(quantile: DepthQuantile, lo: float, target: float) -> float:
    """
    Return D_q at the bracket's lower end where it may reach the target (m), else -inf.

    Where the prefix is beyond the target by MARGIN_M, the plan is likely that height,
    whose band it reports: the band itself, not a run that stops on the target's side
    and then the band (a release from the mudline is the slowest to come to rest: 3.8 s
    each for the finned DPA on WS07).
    """
    prefix = quantile(lo, True)
    if not quantile.banded or prefix < target + MARGIN_M:
        return quantile(lo) if prefix >= target - MARGIN_M else -math.inf
    return quantile.of_band(quantile.band(lo))


def _check_site_data(params: Parameters, target: float, offset: float = 0.0) -> None:
    """
    Refuse a banded plan whose target lies beyond the site data (issue 32 item 5).

    The band censors the samples whose tip is deeper than the site data
    (percentiles.data_depth): a quantile there is unknown, so no height can be said to
    reach it. ``target`` is the target point's depth, ``offset`` its distance above the
    tip (m).
    """
    limit = data_depth(params)
    tip = target + offset
    if params.uncertainty_parameters and tip > limit:
        source = ("uncertainty.data_depth" if params.uncertainty_data_depth
                  else "the site profile's last point")
        where = f" puts the tip at {tip:g} m," if offset else ""
        raise PredictionError(
            f"target_depth = {target:g} m{where} is beyond the site data ({limit:g} m, "
            f"{source}): "
            "the band censors the samples deeper, so no height can be said to reach it; "
            "set uncertainty.data_depth deeper to plan on the strength extrapolated below")


def _beyond_profile(params: Parameters, depth_m: float | None) -> bool:
    """Return True when a site profile is given and ``depth_m`` lies below its last point."""
    profile = SoilProfile.from_parameters(params)
    return bool(profile.tabulated and depth_m is not None and depth_m > profile.last_depth)


def _plan_at(quantile: DepthQuantile, params: Parameters, target: float, c: float, u0: float,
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
        p10 = p50 = p90 = nominal.final_depth
        d_here = nominal.final_depth - extra["target_offset"]
        impact = nominal.impact_speed
        slope = (quantile(min(height + dh, hi)) - d_here) / dh
    else:
        d_here = quantile.of_band(band)
        p10, p50, p90 = band.final_depth_p10, band.final_depth_p50, band.final_depth_p90
        impact = band.impact_speed_p50
        slope = (quantile(min(height + dh, hi), True, exact=True)
                 - quantile(height, True, exact=True)) / dh
    return DropPlan(target, c, True, float(height), u0, impact, p10, p50, p90, d_here,
                    deepest, terminal, float(slope) if math.isfinite(slope) else None,
                    mudline, band, nominal, quantile.evaluations,
                    beyond_profile=_beyond_profile(params, p90), **extra)
