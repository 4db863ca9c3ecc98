# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Each sample's final depth bounded by its runs from other heights (docs/planning.md, "Speed").

A sample's final depth grows with its impact speed: the soil phase is autonomous in
(d, u), so two trajectories from the mudline cannot cross, and the faster one is faster
at every depth. From a run at an impact speed at most this height's, a sample ends at
least as deep as it got there (its rest, its depth when the run stopped, or where it
was failed), or fails (ranked deepest): it gets there sooner. The other way holds only
where no failure can come between: a slower sample may creep on the rate law's balance
for longer than the time limit where a faster one came to rest (issue 31 item 11: 43
samples of the finned DPA on WS11 rested at 4.505 m within 6 s and failed at 4.435 m).
So an upper bound, its rest D_b from a run at an impact speed at least this height's, is
kept only where the sample also rested, at D_a, from one at most this height's, before
LATE_REST_S, and the clay holds it at rest all the way between, du/dt(d, 0) <=
-HOLD_M_S2 for d in [D_a, D_b]: it reaches D_a in time and, slowing down by at least
HOLD_M_S2 once there, rests before D_b within (its speed) / HOLD_M_S2.

For the quantile D_q this places most samples without running them: with lower bounds
l_i and upper bounds u_i, D_q's order statistics lie between those of the l and of the
u (L and U), so a sample with u_i < L ranks below them, one with l_i > U above, and
neither moves D_q whatever its depth: only the others are run (:func:`run_samples`),
the placed ones standing in with a depth on their side. Per sample, not per height, as
each sample's impact speed is monotone in the height on its own (rising below its
terminal speed, falling above it). Units: m, m/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from anchor_predictor.physics.integrate import creep
from anchor_predictor.physics.prediction.predictor import MAX_TIME_S
from anchor_predictor.physics.prediction.start import start_state
from anchor_predictor.physics.schema.parameters import Parameters
from anchor_predictor.physics.studies import band
from anchor_predictor.physics.studies.band import Ensemble
from anchor_predictor.physics.studies.sample_depths import SampleDepths, sample_depths_of

# A sample is placed only clear of L and U by this much (m): the monotony holds to the
# integration's tolerance (~1e-6 m), the balance's paths (docs/model.md C19) to their lag.
MARGIN_M = 1e-3
# The lower run's rest must come this soon (s), leaving the time limit's other half for
# the slowing down past it (at most 100 m/s / HOLD_M_S2 = 1000 s).
LATE_REST_S = 0.5 * MAX_TIME_S
HOLD_M_S2 = 0.1
# Upper bounds checked beyond U's position: at least this many ranks (or n / 32), for the
# few a check refuses (1-2 % of the finned DPA's on WS11 creep to their rest).
SPARE = 64


@dataclass(frozen=True)
class RunBounds:
    """One run's bounds per sample (m, tip depth with the model error) and impact speeds."""

    impact_speed: np.ndarray    # m/s
    lower: np.ndarray           # m: the sample ends at least this deep (-inf: unknown)
    rest: np.ndarray            # m: where it rested before LATE_REST_S (inf: it did not)


def run_bounds(impact_speed: np.ndarray, final_depth: np.ndarray, time_to_rest: np.ndarray,
               failure_depth: np.ndarray, moving: np.ndarray | None = None,
               moving_depth: np.ndarray | None = None) -> RunBounds:
    """
    Return the bounds a run gives (arrays over the samples; NaN depth: not at rest).

    At rest: its depth. Still moving (``moving``, ``moving_depth``): the depth it
    reached. Failed: where it was failed.
    """
    rested = np.isfinite(final_depth)
    lower = np.where(rested, final_depth, failure_depth)
    if moving is not None and len(moving):
        lower[moving] = moving_depth
    with np.errstate(invalid="ignore"):
        rest = np.where(rested & (time_to_rest < LATE_REST_S), final_depth, math.inf)
    return RunBounds(np.asarray(impact_speed, float),
                     np.where(np.isfinite(lower), lower, -math.inf), rest)


class SampleBounds:
    """The runs of one ensemble from several heights, bounding each sample at another."""

    def __init__(self) -> None:
        self._runs: dict[float, RunBounds] = {}

    def add(self, height: float, bounds: RunBounds) -> None:
        """Keep a run's bounds (m) from a release at ``height`` (m)."""
        self._runs[height] = bounds

    def at(self, height: float, impact_speed: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """
        Return each sample's (lower, rest below, rest above) (m) from a release at ``height``.

        From the kept runs at other heights: the deepest lower bound and the deepest rest
        of those whose impact speed was no faster than this one's (-inf where none), the
        shallowest rest of those no slower (inf where none).
        """
        lower = np.full(len(impact_speed), -math.inf)
        below, above = lower.copy(), np.full(len(impact_speed), math.inf)
        for h, run in self._runs.items():
            if h == height:
                continue
            slower = run.impact_speed <= impact_speed
            np.maximum(lower, np.where(slower, run.lower, -math.inf), out=lower)
            np.maximum(below, np.where(slower & np.isfinite(run.rest), run.rest, -math.inf),
                       out=below)
            np.minimum(above, np.where(run.impact_speed >= impact_speed, run.rest, math.inf),
                       out=above)
        return lower, below, above


def _held(ens: Ensemble, rows: np.ndarray, below: np.ndarray, above: np.ndarray
          ) -> np.ndarray:
    """
    Return where the clay holds the samples ``rows`` at rest from ``below`` to ``above``.

    (m, with the model error: their rests from slower and faster runs.) du/dt(d, 0) <=
    -HOLD_M_S2 at every depth between them: a grid and the right-hand side's depth
    kinks, as ``integrate.creep``'s.
    """
    held = np.isfinite(below) & np.isfinite(above) & (below <= above)
    rows, below, above = rows[held], below[held], above[held]
    if not len(rows):
        return held
    # The rests are of the final depth with the model error; the clay is at the tip's.
    factor, error = ens.model_factor[rows], ens.model_error[rows]
    top = (below - error) / factor
    reach = np.maximum((above - error) / factor - top, 0.0)
    depths = creep._depths(top, reach, creep.depth_kinks(ens.tables))
    width = depths.shape[1]
    rep = np.repeat(rows, width)
    fins = None if ens.fin_weights is None else np.asarray(ens.fin_weights)[rep].T
    at_rest = ens.tables.acceleration(np.asarray(ens.density_ratio)[rep],
                                      np.asarray(ens.strength_weights)[rep].T,
                                      np.asarray(ens.rate_parameter)[rep], depths.ravel(),
                                      np.zeros(len(rep)), fins)
    held[held] = (at_rest.reshape(-1, width) <= -HOLD_M_S2).all(axis=1)
    return held


@dataclass(frozen=True)
class Placed:
    """The samples a quantile's bounds place: below or above its order statistics."""

    below: np.ndarray       # bool per sample
    above: np.ndarray

    @property
    def to_run(self) -> np.ndarray:
        """Return the indices of the samples left to run."""
        return np.flatnonzero(~self.below & ~self.above)


def place(ens: Ensemble, bounds: tuple[np.ndarray, np.ndarray, np.ndarray], q: float,
          offset: np.ndarray, limit: float) -> Placed:
    """
    Return the samples whose bounds put them below or above D_q's order statistics.

    ``bounds`` are :meth:`SampleBounds.at`'s (lower, rest below, rest above), tip
    depths (m); D_q is of the point depths (tip less ``offset``, per sample), those
    deeper than ``limit`` (m of tip depth) and the failed ranked deepest, as
    ``quantile.kth_quantile``'s position (n - 1) q between two order statistics. The
    rests above are upper bounds only where the clay holds the sample (module doc),
    checked for the samples that can rank below L or set U alone: those whose rest
    above is within SPARE ranks of U's position (a check only raises a bound).
    """
    lower, below, above = bounds
    n = len(lower)
    with np.errstate(invalid="ignore"):
        rank_lo = np.where(lower > limit, math.inf, lower - offset)
        raw_hi = np.where(above > limit, math.inf, above - offset)
    pos = (n - 1) * q
    first, second = math.floor(pos), math.ceil(pos)
    low = float(np.partition(rank_lo, first)[first])       # L: D_q's order stats >= it
    spare = min(n - 1, second + max(SPARE, n // 32))
    rows = np.flatnonzero(raw_hi <= np.partition(raw_hi, spare)[spare])
    rank_hi = np.full(n, math.inf)
    held = _held(ens, rows, below[rows], above[rows])
    rank_hi[rows[held]] = raw_hi[rows[held]]
    high = float(np.partition(rank_hi, second)[second])    # U: >= them
    return Placed(rank_hi < low - MARGIN_M, rank_lo > high + MARGIN_M)


def run_samples(params: Parameters, rows: np.ndarray, *, drop_height: float,
                speed: float = 0.0, watch=None) -> SampleDepths:
    """
    Return the final depths of the band's samples ``rows`` alone, from a release.

    As ``band.band_or_depths`` (``watch`` over these rows, indexed as ``rows``), the
    samples' final depths as in the whole band (each runs on its own steps: equal to
    ~1e-11 m, the sums of its vector operations rounded in another order), always a
    :class:`SampleDepths`, unfinished where ``watch`` stopped it.
    """
    d0, u0 = start_state(None, drop_height, None, speed)
    ens = band.ensemble_for(params).rows(rows)
    error, factor = ens.model_error, ens.model_factor

    def soil_watch(final_d, failed, ids, depths):
        return watch(final_d * factor + error, failed, ids, depths * factor[ids] + error[ids])

    with np.errstate(over="ignore", invalid="ignore"):
        final, t_rest, impact, soil = band.run(ens, d0, u0, record=0,
                                               watch=None if watch is None else soil_watch)
    return sample_depths_of(soil, final, t_rest, impact, factor, error, len(rows))
