# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The banded plan's false-position steps close in from both ends (issue 31, item 11).

The Figure 3 anchor on the hand vanes anchor-profile makes of the Hindley Mill
embankment at WS12 (``--direct --location WS12 --top carry``, the profile written out
below), 35 m at 90 %. A run stopped early on the target's side gives a bound on D_q
nearer the target than D_q is, and the old Illinois step halved the weight of the end it
had just moved instead of the one it kept: from below, every step landed a little above
the last (6.37, 6.42, 6.69, ... 7.27 m) and the plan took 34 full-ensemble evaluations on
4,096 samples (25 and 13.5 s of CPU on the default 16,384). Counted, not timed: the
evaluations of the full ensemble, through the plan's progress callback.
"""

from __future__ import annotations

import numpy as np
import pytest

from anchor_predictor.model import load_parameters, plan_drop, predict_band
from anchor_predictor.physics.studies import height_search

from ...helpers import REPO

WS12 = {"soil.profile_depth": [0.0, 2.6, 2.8, 3.7, 3.9, 4.6, 5.7, 6.6, 6.8, 7.8, 8.6],
        "soil.profile_strength": [36000.0, 36000.0, 25000.0, 28000.0, 24000.0, 34000.0,
                                  17000.0, 9000.0, 11000.0, 24000.0, 10000.0],
        "uncertainty.samples": 4096,
        # Planned below the 8.6 m of data, on the strength extrapolated there: stated,
        # as the band censors beyond the profile's last point otherwise (issue 32).
        "uncertainty.data_depth": 1000.0}
# Full-ensemble evaluations at most: about the two prefix guesses, a handful of
# false-position steps and the exact values where a bound falls in the 5 mm window
# (10 now; 34 with the old step).
FULL_EVALUATIONS = 14


@pytest.fixture(scope="module")
def ws12():
    return load_parameters(REPO / "config" / "scenarios" /
                           "figure3_uncertain.yaml").updated(WS12)


def test_the_ws12_plan_takes_few_full_evaluations_and_is_the_smallest(ws12):
    kinds = []
    plan = plan_drop(ws12, 35.0, 0.9, progress=lambda what, height, n: kinds.append(what))
    assert plan.reachable
    assert kinds.count("full") <= FULL_EVALUATIONS, kinds
    # The plan is still the one promised, held to predict_band on the same samples.
    band = predict_band(ws12, drop_height=plan.drop_height)
    at_plan = float(np.quantile(band.final_depth, 0.1))
    assert at_plan == pytest.approx(plan.quantile_depth, abs=1e-9)
    assert 35.0 <= at_plan <= 35.0 + height_search.DEPTH_TOLERANCE_M
    below = predict_band(ws12, drop_height=0.99 * plan.drop_height)
    assert float(np.quantile(below.final_depth, 0.1)) < 35.0


class Analytic:
    """A quantile with D_q(H) known: the full ensemble's and a prefix offset from it."""

    def __init__(self, full, offset):
        self.full, self.offset = full, offset
        self.runs = []      # (H, on the prefix)

    def __call__(self, height, coarse=False, exact=False):
        self.runs.append((height, coarse))
        return self.full(height) + (self.offset if coarse else 0.0)

    def bounds(self, height, coarse=False):
        return (self(height, coarse),) * 2


@pytest.mark.parametrize("offset", [0.3, -0.3, 0.02, -0.02])
def test_the_guesses_bracket_the_root_and_few_full_runs_follow(offset):
    # D_q(H) = 10 + 2 sqrt(H) (m), linear in s = sqrt(H) as near a release at rest, with
    # a prefix offset by 30 or 2 cm: the second guess goes past its shifted root, so the
    # first two full runs bracket the root (each run inside a bracket costs a few of its
    # samples, sample_bounds) and the false-position steps end it.
    quantile = Analytic(lambda h: 10.0 + 2.0 * np.sqrt(h), offset)
    height = height_search.banded_root(quantile, 15.0, 0.0, 1000.0, quantile.full(1000.0))
    assert 15.0 <= quantile.full(height) <= 15.0 + height_search.DEPTH_TOLERANCE_M
    full = list(dict.fromkeys(h for h, coarse in quantile.runs if not coarse))
    first, second = quantile.full(full[0]) - 15.0, quantile.full(full[1]) - 15.0
    assert first * second < 0.0
    assert len(full) <= 6


def test_a_step_over_the_root_where_both_guesses_fall_on_one_side():
    # Both below: from the higher, on by twice the secant's distance, across the root.
    def g(h):
        return 2.0 * np.sqrt(h) - 5.0      # root at H = 6.25 m
    bracket = height_search.Bracket(0.0, None, 1000.0, g(1000.0))
    for h in (4.0, 5.0):
        bracket.move(h, g(h))
    height_search.step_over(g, bracket)
    assert bracket.ga is not None and bracket.ga < 0.0 <= bracket.gb
    assert 5.0 <= bracket.a < 6.25 <= bracket.b < 9.0
    # Both above, the other way.
    bracket = height_search.Bracket(0.0, None, 1000.0, g(1000.0))
    for h in (9.0, 7.0):
        bracket.move(h, g(h))
    height_search.step_over(g, bracket)
    assert bracket.a > 4.0 and bracket.ga < 0.0 and bracket.b == 7.0
