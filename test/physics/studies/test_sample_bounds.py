# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
A plan's runs skip the samples their runs from other heights place (issue 31, item 11).

``sample_bounds``: a sample's final depth grows with its impact speed, so its runs from
other heights bound it, and the samples whose bounds put them below or above D_q's
order statistics are not run. Held to the full band's samples at the same height, each
placed sample on its side and D_q unchanged, on the finned DPA over the hand vanes
anchor-profile makes of the Hindley Mill embankment at WS11 (``--direct --location
WS11 --top carry``, written out below), where samples sink on their balance for minutes:
a slower release can fail there (no rest in the hour) where a faster one rested, which is
why an upper bound needs the clay to hold the sample all the way between two rests.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from anchor_predictor.model import load_parameters, plan_drop, predict_band
from anchor_predictor.physics.prediction.start import start_state
from anchor_predictor.physics.studies import band as band_module
from anchor_predictor.physics.studies import height_search
from anchor_predictor.physics.studies.quantile import DepthQuantile, kth_quantile
from anchor_predictor.physics.studies.sample_bounds import (MARGIN_M, SampleBounds, _held,
                                                            place, run_bounds, run_samples)

from ...helpers import REPO

WS11 = {"soil.profile_depth": [0.0, 3.85, 4.75, 5.6, 6.8],
        "soil.profile_strength": [24000.0, 24000.0, 14000.0, 7000.0, 7000.0],
        "uncertainty.parameters": ["soil.strength_scale", "soil.adhesion_factor",
                                   "soil.rate_parameter"],
        "uncertainty.cov": [0.3, 0.2, 0.3], "uncertainty.samples": 2048,
        # Planned below the 6.8 m of data, on the strength extrapolated there (issue 32).
        "uncertainty.data_depth": 1000.0}
Q = 0.1
HEIGHTS = (4.30, 4.42, 4.55)        # m: about the 15 m plan's bracket at 90 %


@pytest.fixture(scope="module")
def ws11():
    return load_parameters(REPO / "config" / "scenarios" / "finned_dpa.yaml").updated(WS11)


@pytest.fixture(scope="module")
def bands(ws11):
    return {h: predict_band(ws11, drop_height=h) for h in HEIGHTS}


def impact(params, height):
    ens = band_module.ensemble_for(params)
    n = params.uncertainty_samples
    return band_module.impact_speeds(ens, *start_state(None, height, None, 0.0))[0][:n]


def recorded(params, bands, heights):
    store = SampleBounds()
    for h in heights:
        b = bands[h]
        store.add(h, run_bounds(impact(params, h), b.final_depth, b.time_to_rest,
                                b.failure_depth))
    return store


def test_a_slower_release_fails_where_a_faster_one_rested(ws11, bands):
    low, high = bands[HEIGHTS[1]], bands[HEIGHTS[2]]
    flipped = np.flatnonzero(~np.isfinite(low.final_depth) & np.isfinite(high.final_depth))
    # Samples resting from the higher release and not in the hour from the lower one:
    # an upper bound from the first alone would rank them shallower than they rank.
    assert len(flipped) > 0
    ens = band_module.ensemble_for(ws11)
    at_lower = bands[HEIGHTS[0]].final_depth[flipped]
    below = np.where(np.isfinite(at_lower), at_lower, -math.inf)
    assert not _held(ens, flipped, below, high.final_depth[flipped]).any()


def test_every_sample_ends_within_its_bounds(ws11, bands):
    lo_h, mid, hi_h = HEIGHTS
    lower, below, above = recorded(ws11, bands, (lo_h, hi_h)).at(mid, impact(ws11, mid))
    depth = bands[mid].final_depth
    rested = np.isfinite(depth)
    assert (depth[rested] >= lower[rested] - 1e-6).all()
    # A failed sample ranks deepest, above any lower bound; an upper bound is kept only
    # where the clay holds the sample between its rests, and there it rests.
    ens = band_module.ensemble_for(ws11)
    rows = np.arange(len(depth))
    held = _held(ens, rows, below, above)
    assert held.sum() > 0.5 * len(depth)
    assert rested[held].all()
    assert (depth[held] <= above[held] + 1e-6).all()


def test_placed_samples_lie_on_their_side_and_leave_the_quantile(ws11, bands):
    lo_h, mid, hi_h = HEIGHTS
    store = recorded(ws11, bands, (lo_h, hi_h))
    n = ws11.uncertainty_samples
    ens = band_module.ensemble_for(ws11)
    placed = place(ens, store.at(mid, impact(ws11, mid)), Q, np.zeros(n), math.inf)
    # Most samples are placed: a run of the rest is a small part of the band's.
    assert len(placed.to_run) < 0.2 * n
    rank = np.where(np.isfinite(bands[mid].final_depth), bands[mid].final_depth, math.inf)
    order = np.sort(rank)
    pos = (n - 1) * Q
    first, second = order[math.floor(pos)], order[math.ceil(pos)]
    assert (rank[placed.below] < first).all()
    assert (rank[placed.above] > second).all()


def test_runs_of_the_unplaced_samples_give_the_full_bands_quantile(ws11, bands):
    lo_h, mid, hi_h = HEIGHTS
    quantile = DepthQuantile(ws11, Q, 0.0)     # no target: every run to D_q itself
    for h in (lo_h, hi_h):
        quantile(h)
    assert quantile(mid) == pytest.approx(quantile.of_band(bands[mid]), abs=1e-9)
    # Its samples' depths are the band's (each sample's steps are its own).
    rows = np.arange(0, ws11.uncertainty_samples, 7)
    run = run_samples(ws11, rows, drop_height=mid)
    full = bands[mid]
    assert np.array_equal(np.isfinite(run.final_depth), np.isfinite(full.final_depth[rows]))
    ok = np.isfinite(run.final_depth)
    assert np.allclose(run.final_depth[ok], full.final_depth[rows][ok], rtol=0, atol=1e-9)
    # Where a failed one was failed: on a balance path, whose end a threshold on its lag
    # decides (a grid interval, 2.5e-5 m here, for a sum rounded in another order), as
    # close as the bounds' margin asks.
    failed = np.isnan(run.final_depth)
    assert failed.any()
    assert np.allclose(run.failure_depth[failed], full.failure_depth[rows][failed],
                       rtol=0, atol=0.1 * MARGIN_M, equal_nan=True)


def test_the_ws11_plan_is_the_full_ensembles(ws11):
    plan = plan_drop(ws11, 15.0, 0.9)
    # Held to predict_band on the same samples, at the plan and 1 % below it.
    band = predict_band(ws11, drop_height=plan.drop_height)
    quantile = DepthQuantile(ws11, Q, 0.0)
    at_plan = quantile.of_band(band)
    assert at_plan == pytest.approx(plan.quantile_depth, abs=1e-9)
    assert 15.0 <= at_plan <= 15.0 + height_search.DEPTH_TOLERANCE_M
    below = predict_band(ws11, drop_height=0.99 * plan.drop_height)
    assert quantile.of_band(below) < 15.0
    ranks = np.where(np.isfinite(band.final_depth), band.final_depth, math.inf)
    assert kth_quantile(ranks[np.isfinite(ranks)], len(ranks), Q) == pytest.approx(at_plan)
