# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The plan's evaluator: D_q(H), the q-quantile of the final tip depth from a release at H.

Over the parameters' uncertainty (``studies.band``) with the failed samples ranked
deepest (censored, docs/planning.md), on the full ensemble or on its Sobol prefix
(``COARSE_SAMPLES`` points of the same sequence); each run of the samples stops once
what the search needs of D_q is certain (:class:`QuantileWatch`); without a band, the
deterministic final depth. ``studies.planning`` searches the height on it. A target
stated for the anchor's top or padeye (``anchor.embedment.POINTS``) is a depth of that
point: each sample's tip depth less its offset (``offset``, per sample), the quantile
taken after. Units: m, m/s.
"""

from __future__ import annotations

import math

import numpy as np

from anchor_predictor.physics.integrate.vector import WATCH_EVERY
from anchor_predictor.physics.prediction.predictor import MAX_DEPTH_M, predict
from anchor_predictor.physics.prediction.start import PredictionError, start_state
from anchor_predictor.physics.schema.parameters import Parameters
from anchor_predictor.physics.studies.band import (BandPrediction, band_or_depths, ensemble_for,
                                                   impact_speeds, predict_band)
from anchor_predictor.physics.studies.percentiles import data_depth
from anchor_predictor.physics.studies.sample_bounds import (RunBounds, SampleBounds, place,
                                                            run_bounds, run_samples)
from anchor_predictor.physics.studies.sample_depths import SampleDepths

# Sobol prefix that brackets the root before the full ensemble refines it.
COARSE_SAMPLES = 512
# A run decided on the target's side stops once no more than this share of its samples
# still moves, or after this many steps (QuantileWatch): the bands of the bundled and shared
# profiles take 16-100 steps, samples creeping at the rate law's threshold all 100,000.
STRAGGLERS = 0.05
STALL_STEPS = 512


def kth_quantile(known: np.ndarray, n: int, q: float) -> float:
    """
    Return the linear quantile ``q`` of ``n`` values of which ``known`` rest (m).

    The other n - len(known) rank above them; NaN where the interpolation touches one.
    percentiles.censored_quantile's formula on the same two order statistics (found by
    partition, not a sort: the watch asks often).
    """
    pos = (n - 1) * q
    lo, hi = math.floor(pos), math.ceil(pos)
    if hi >= len(known):
        return math.nan
    part = np.partition(known, (lo, hi))
    return float(part[lo] + (pos - lo) * (part[hi] - part[lo]))


def final_depth_quantile(final_depth: np.ndarray, q: float,
                         limit: float | np.ndarray = math.inf) -> float:
    """
    Return D_q of a band's final depths (m, NaN where a sample failed): the plan's rule.

    The failed samples, and those deeper than ``limit`` (the site data's depth, m:
    percentiles.data_depth), rank deepest (censored, as the band's); a quantile among
    them is beyond the model's limit or the site data: MAX_DEPTH_M, deeper than any
    sample within (docs/planning.md). PredictionError when no sample rests.
    """
    failed = ~np.isfinite(final_depth)
    if failed.all():
        raise PredictionError("no sample of the band comes to rest: no plan")
    with np.errstate(invalid="ignore"):
        within = ~failed & (final_depth <= limit)   # ``limit`` one value or per sample
    depth = kth_quantile(final_depth[within], len(final_depth), q)
    return float(MAX_DEPTH_M) if math.isnan(depth) else depth


def sample_offsets(offset, n: int) -> np.ndarray:
    """Return the ``n`` samples' offsets (m): one value for all, or the first n given."""
    offset = np.asarray(offset, float)
    return np.broadcast_to(offset, (n,)) if offset.ndim == 0 else offset[:n]


class QuantileWatch:
    """
    Stops a run of the band's samples once what the search needs of D_q(H) is known.

    Each sample still moving ends at least as deep as it is, or fails (ranked deepest):
    D_q lies between the quantile with the moving samples where they are (``low``) and
    with them failed (``high``). The run stops when the two are equal (D_q exact: the
    samples at or below the quantile have all come to rest; unless not ``known_stops``:
    a run of the full ensemble goes on to give the band, which the plan reports should
    the search end at its height, for little more), or, with a ``target``,
    when both lie on one side of it once no more than STRAGGLERS of the samples move or
    the run has taken STALL_STEPS (samples creeping at the rate law's threshold speed
    take the solver's every step: docs/planning.md, "Speed"). The deep side begins
    ``window`` (m) beyond the target: a D_q within [target, target + window], which the
    search would ask for exactly, runs on to its value.
    """

    def __init__(self, n: int, q: float, target: float | None, known_stops: bool = True,
                 offset=0.0, limit: float = math.inf, window: float = 0.0):
        self.n, self.q, self.target, self.window = n, q, target, window
        self.known_stops = known_stops
        # m, per sample: the depths watched are the target point's (tip less offset).
        self.offset = sample_offsets(offset, n)
        self.limit = limit      # m of tip depth: deeper is beyond the site data
        self.low = self.high = math.nan
        self.calls = 0

    def bounds(self, final_depth, failed, moving, moving_depth) -> tuple[float, float]:
        """Return (low, high) of D_q (m), the limit standing in for beyond it."""
        # Beyond the site data is censored (the tip's limit in the watched point's
        # depths); a moving sample there only goes deeper.
        limit = self.limit - self.offset
        with np.errstate(invalid="ignore"):
            rested = final_depth[np.isfinite(final_depth) & (final_depth <= limit)]
        moving_depth = moving_depth[moving_depth <= limit[moving]]
        high = kth_quantile(rested, self.n, self.q)
        low = kth_quantile(np.concatenate([rested, moving_depth]), self.n, self.q)
        return (float(MAX_DEPTH_M) if math.isnan(low) else low,
                float(MAX_DEPTH_M) if math.isnan(high) else high)

    def __call__(self, final_depth, failed, moving, moving_depth) -> bool:
        """Return True when the run may stop (see the class doc)."""
        self.calls += 1
        if not np.isfinite(final_depth).any():
            return False        # one sample must rest: all failing is "no rest" (NaN)
        # A moving sample's point ends at least as deep as it is, as its tip does.
        final_depth = final_depth - self.offset
        moving_depth = moving_depth - self.offset[moving]
        self.low, self.high = self.bounds(final_depth, failed, moving, moving_depth)
        stalled = self.calls * WATCH_EVERY >= STALL_STEPS
        if self.low == self.high:
            return self.known_stops or stalled
        settled = len(moving) <= STRAGGLERS * self.n or stalled
        return (self.target is not None and settled
                and (self.high < self.target or self.low >= self.target + self.window))


class DepthQuantile:
    """
    Quantile D_q(H) of the final depth from a release at H.

    q = 1 - confidence; on the full ensemble or (``coarse``) on its Sobol prefix. With a
    band, each height's samples run only until D_q is known or, with ``target``, its
    side of the target is (:class:`QuantileWatch`): then ``exact(height)`` is False and the
    value a bound on that side. Values are kept by height.

    ``offset`` (m, 0: the tip) is the distance from the tip to the point the depths are
    of, one value or one per sample of the full ensemble (its prefix takes the first):
    D_q is then the quantile of the samples' point depths, each tip depth less its own
    offset, and without a band the prediction's less the one value.
    """

    def __init__(self, params: Parameters, q: float, start_speed: float,
                 target: float | None = None, progress=None, offset=0.0,
                 window: float = 0.0):
        self.params, self.q, self.start_speed = params, q, start_speed
        self.target, self.progress = target, progress
        # m: the full ensemble's runs go on to D_q within it beyond the target
        # (QuantileWatch), where the plan's search asks for D_q itself.
        self.window = window
        self.offset = offset
        self.evaluations = 0
        self.banded = bool(params.uncertainty_parameters)
        self.coarse_params = params.updated({"uncertainty.samples": min(
            COARSE_SAMPLES, params.uncertainty_samples)}) if self.banded else params
        self._bands: dict[float, BandPrediction] = {}
        self._depths: dict[tuple[float, bool], tuple[float, float]] = {}
        # Per sample, from the runs so far (full ensemble False, prefix True): a height's
        # run is of the samples they do not place (sample_bounds).
        self._samples = {False: SampleBounds(), True: SampleBounds()}
        self.failure = ""       # the last failed prediction's error

    def band(self, height: float) -> BandPrediction:
        """Return the full band from ``height`` (kept)."""
        if height not in self._bands:
            self.evaluations += 1
            self._step("band", height)
            self._bands[height] = predict_band(self.params, drop_height=height,
                                               speed=self.start_speed)
        return self._bands[height]

    def _step(self, what: str, height: float) -> None:
        if self.progress is not None:
            self.progress(what, height, self.evaluations)

    def of_band(self, band: BandPrediction) -> float:
        """
        Return D_q of one band (m), its failed samples ranked deepest (censored).

        A quantile among the failed samples is beyond the model's limit: taken as
        MAX_DEPTH_M, deeper than any sample that rests (docs/planning.md). The formula
        of the search's runs (:func:`kth_quantile`), so that both agree bit for bit.
        """
        offset = sample_offsets(self.offset, len(band.final_depth))
        # Censored where the tip is beyond the site data: the point's limit is less.
        return final_depth_quantile(band.final_depth - offset, self.q,
                                    data_depth(self.params) - offset)

    def exact(self, height: float, coarse: bool = False) -> bool:
        """Return True if D_q(height) was computed exactly (not left as a bound)."""
        low, high = self.bounds(height, coarse)
        return low == high or math.isnan(low)

    def bounds(self, height: float, coarse: bool = False) -> tuple[float, float]:
        """Return (low, high) of D_q(height) as computed so far (equal: exact)."""
        return self._depths[(height, coarse)]

    def __call__(self, height: float, coarse: bool = False, exact: bool = False) -> float:
        """
        Return D_q(height) (m); NaN where the prediction fails (no rest).

        Where a run stopped with D_q only known to lie on one side of the target, the
        bound on that side; ``exact`` asks for the value itself.
        """
        key = (height, coarse)
        if key not in self._depths or (exact and not self.exact(height, coarse)):
            self._depths[key] = self._evaluate(height, coarse, exact)
        low, high = self._depths[key]
        # Without a target a run stops only where D_q is exact (low == high).
        if low == high or math.isnan(low) or self.target is None or high >= self.target:
            return low
        return high

    def _evaluate(self, height: float, coarse: bool, exact: bool) -> tuple[float, float]:
        if not self.banded and (height, not coarse) in self._depths:
            return self._depths[(height, not coarse)]   # the prefix is the whole
        if height in self._bands and not coarse:
            return (self.of_band(self._bands[height]),) * 2
        self.evaluations += 1
        self._step("coarse" if coarse else "full", height)
        try:
            if not self.banded:
                depth = predict(self.params, drop_height=height,
                                speed=self.start_speed).final_depth - float(self.offset)
                return depth, depth
            return self._run(height, coarse, exact)
        except PredictionError as exc:
            self.failure = str(exc)
            return math.nan, math.nan

    def _run(self, height: float, coarse: bool, exact: bool) -> tuple[float, float]:
        """Return (low, high) of D_q(height) from a band's run of the samples not placed."""
        params = self.coarse_params if coarse else self.params
        n, limit = params.uncertainty_samples, data_depth(params)
        ens = ensemble_for(params)
        speeds = impact_speeds(ens, *start_state(None, height, None, self.start_speed))[0]
        assert speeds is not None      # a release: every sample meets the mudline
        impact = speeds[:n]
        bounds = self._samples[coarse].at(height, impact)
        placed = place(ens, bounds, self.q, sample_offsets(self.offset, n), limit)
        rows = placed.to_run
        whole = len(rows) == n
        watch = QuantileWatch(n, self.q, None if exact or not whole else self.target,
                              known_stops=coarse or not whole, offset=self.offset,
                              limit=limit, window=0.0 if coarse else self.window)
        if whole:
            run = band_or_depths(params, drop_height=height, speed=self.start_speed,
                                 watch=watch)
        else:
            # A sample placed below stands in at its rest above (on its side of L).
            run = self._run_rows(params, height, rows, bounds[2], placed.below, watch)
        self._samples[coarse].add(height, _bounds_of(run, impact, rows, bounds[0]))
        if isinstance(run, BandPrediction):
            if not coarse:      # the plan's band, should the search end here
                self._bands[height] = run
            return (self.of_band(run),) * 2
        return watch.low, watch.high    # stopped early (equal: D_q known)

    def _run_rows(self, params: Parameters, height: float, rows: np.ndarray,
                  stand_in: np.ndarray, below: np.ndarray, watch: QuantileWatch
                  ) -> SampleDepths:
        """
        Run the samples ``rows`` alone, ``watch`` seeing every sample.

        The samples placed below D_q stand in at ``stand_in`` (m, a depth on their side),
        those above as failed (ranked deepest).
        """
        n = params.uncertainty_samples
        known = np.where(below, stand_in, math.nan)
        none = np.zeros(n, bool)

        def on_rows(final_depth, failed, ids, depths):
            everyone, failed_all = known.copy(), none.copy()
            everyone[rows], failed_all[rows] = final_depth, failed
            return watch(everyone, failed_all, rows[ids], depths)

        run = run_samples(params, rows, drop_height=height, speed=self.start_speed,
                          watch=on_rows)
        if not len(run.moving):     # ran to the end: D_q from every sample at rest
            on_rows(run.final_depth, run.failed, run.moving, run.moving_depth)
        return run


def _bounds_of(run, impact: np.ndarray, rows: np.ndarray, lower: np.ndarray) -> RunBounds:
    """Return a run's bounds per sample; the placed ones keep their ``lower`` (no rest)."""
    if isinstance(run, BandPrediction):
        assert run.failure_depth is not None     # every band gives it
        return run_bounds(impact, run.final_depth, run.time_to_rest, run.failure_depth)
    got = run_bounds(impact[rows], run.final_depth, run.time_to_rest, run.failure_depth,
                     run.moving, run.moving_depth)
    if len(rows) == len(impact):
        return got
    lower, rest = lower.copy(), np.full(len(impact), math.inf)
    lower[rows], rest[rows] = got.lower, got.rest
    return RunBounds(impact, lower, rest)
