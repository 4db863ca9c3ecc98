# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The search over release heights for a plan (:mod:`.planning`, docs/planning.md).

Which heights come to rest (a bracket end where a prediction fails), which end of the
bracket is deeper, and the root of D_q(H) = target: with a band, guesses on the Sobol
prefix then Illinois false-position steps on the full ensemble's bracket, in s = sqrt(H)
(docs/planning.md, "Root finding"). D_q is ``quantile.DepthQuantile``. Units: m.
"""

from __future__ import annotations

import math

from scipy.optimize import brentq

from anchor_predictor.physics.prediction.start import MAX_HEIGHT_M, PredictionError
from anchor_predictor.physics.studies.quantile import DepthQuantile

# Stop when the planned height's quantile is this close to the target (m).
DEPTH_TOLERANCE_M = 0.005
HEIGHT_TOLERANCE_M = 1e-3
# Full-ensemble evaluations of the root search at most (it ends at the bracket's upper
# end); a bracket halves at least every third one (Illinois), so 1 mm is met far sooner.
MAX_FULL_EVALUATIONS = 60
# The first root guesses: the prefix's root, then shifted by its offset from the full
# ensemble at the first (cheap and close where the offset varies slowly with H).
PREFIX_GUESSES = 2
PREFIX_XTOL = 0.01      # sqrt(m): 2 sqrt(H) x 0.01 of height, 12 cm at 36 m
# The second guess goes on past its root by this fraction of its step from the first.
OVERSHOOT = 0.5
# Where both guesses land on one side of the target: steps over the root (``step_over``).
STEP_OVER = 2.0
OVER_TRIES = 3


def deeper(quantile: DepthQuantile, lo: float, hi: float) -> bool:
    """
    Return True if D_q is deeper at ``lo`` than at ``hi`` (on the Sobol prefix).

    From their bounds where the runs stopped early, the exact values only where the
    bounds overlap.
    """
    for exact in (False, True):
        (lo_low, lo_high), (hi_low, hi_high) = (quantile.bounds(lo, True),
                                                quantile.bounds(hi, True))
        if lo_high < hi_low or hi_high < lo_low or lo_low == lo_high == hi_low == hi_high:
            return lo_low > hi_high
        quantile(lo, True, exact=True), quantile(hi, True, exact=True)
    return quantile(lo, True) > quantile(hi, True)


def resting_range(quantile: DepthQuantile) -> tuple[float, float, tuple | None]:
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


class _Found(Exception):
    """The search met a height whose D_q is within the tolerance above the target."""

    def __init__(self, height: float):
        super().__init__(height)
        self.height = height


def banded_root(quantile: DepthQuantile, target: float, lo: float, hi: float,
                deepest: float) -> float:
    """
    Return the smallest H in [lo, hi] (m) whose full-ensemble D_q reaches ``target``.

    D_q rises with H here (D_q(lo) < target <= D_q(hi) = ``deepest``). The plan is a
    height with target <= D_q(H) <= target + DEPTH_TOLERANCE_M on the full ensemble
    (D_q is monotone, so no lower height reaches the target by more than that), or the
    upper end of a bracket narrower than HEIGHT_TOLERANCE_M (D_q may jump where a
    sample at the quantile stops resting). The search runs in s = sqrt(H), where D_q
    is nearly linear at small heights (the impact speed goes as sqrt(H)): two guesses
    from the Sobol prefix, the second shifted by the first's offset from the full
    ensemble; a step over the root where both fell on one side (:func:`step_over`);
    then false-position steps with the Illinois rule on the full ensemble's bracket.
    """
    tol = DEPTH_TOLERANCE_M
    aim = target + 0.5 * tol

    def g(h: float) -> float:
        depth = quantile(h)
        if target <= depth <= target + tol:
            depth = quantile(h, exact=True)
            if target <= depth <= target + tol:
                raise _Found(h)
        # Where the run stopped on one side: the bound with the moving samples where
        # they are, nearer D_q than the other on either side (on the same side).
        return quantile.bounds(h)[0] - aim

    if deepest <= target + tol:
        return hi
    try:
        bracket = Bracket(lo, None, hi, deepest - aim)
        # The prefix's root as it is first (the same sequence: no offset expected; the
        # one at the top, where the tip is far beyond the target, was 1.5 m on WS11 and
        # cost two full runs), then shifted by what the full ensemble adds at the first.
        offset = 0.0
        for n in range(PREFIX_GUESSES):
            h = prefix_root(quantile, aim - offset, bracket.a, bracket.b)
            if n:
                # On past the shifted root, away from the last guess, so that the two
                # more likely bracket the root (runs inside a bracket cost a few of
                # their samples, quantile.DepthQuantile).
                last = math.sqrt(bracket.tried[-1][0])
                h = (math.sqrt(h) + OVERSHOOT * (math.sqrt(h) - last)) ** 2
            inside = bracket.inside(h)
            if inside is None:
                return bracket.b
            bracket.move(inside, g(inside))
            # The full run's middle where it stopped on a side, the prefix's value.
            offset = (0.5 * sum(quantile.bounds(inside))
                      - quantile(inside, True, exact=True))
        step_over(g, bracket)
        return false_position(g, bracket)
    except _Found as found:
        return found.height


class Bracket:
    """The root's bracket in H (m): g(a) < 0 <= g(b) (``ga`` None: g(a) not known yet)."""

    def __init__(self, a: float, ga: float | None, b: float, gb: float):
        self.a, self.ga, self.b, self.gb = a, ga, b, gb
        self.tried: list[tuple[float, float]] = []     # (H, g) of the evaluations

    def inside(self, h: float) -> float | None:
        """Return ``h`` if strictly inside, else the midpoint in sqrt(H) (None: no float)."""
        a, b = self.a, self.b
        if not a < h < b:
            h = (0.5 * (math.sqrt(a) + math.sqrt(b))) ** 2
        return h if a < h < b else None

    def move(self, h: float, gh: float) -> int:
        """Move the end on g's side to ``h``; return which moved (-1: a, 1: b)."""
        self.tried.append((h, gh))
        if gh < 0.0:
            self.a, self.ga = h, gh
            return -1
        self.b, self.gb = h, gh
        return 1


def false_position(g, bracket: Bracket) -> float:
    """Return the bracket's upper end (m) once false-position steps have narrowed it."""
    if bracket.ga is None:
        bracket.ga = g(bracket.a)
    kept = 0            # the end the last step moved (-1: a, 1: b)
    for _ in range(MAX_FULL_EVALUATIONS):
        if bracket.b - bracket.a <= HEIGHT_TOLERANCE_M:
            break
        a, b, ga, gb = bracket.a, bracket.b, bracket.ga, bracket.gb
        sa, sb = math.sqrt(a), math.sqrt(b)
        h = bracket.inside((sa + (sb - sa) * ga / (ga - gb)) ** 2)
        if h is None:
            break       # no float between them
        side = bracket.move(h, g(h))
        # Illinois: the end kept again halves its weight, so that the other end moves to
        # the root rather than creeping to it from one side (the values are bounds on
        # the target's side where a run stopped early, nearer the target than D_q:
        # without it 25 steps on WS12, test_plan_search.py).
        if side == kept == -1:
            bracket.gb *= 0.5
        elif side == kept == 1:
            bracket.ga *= 0.5
        kept = side
    return bracket.b


def step_over(g, bracket: Bracket) -> None:
    """
    Bring ``bracket``'s open side to a height just over the root.

    Nothing where the last two guesses bracket the root. Where both prefix guesses fell
    on one side of the target: from the nearer (the
    higher of two below, the lower of two above), on in s = sqrt(H) by STEP_OVER times
    the secant's distance to the root (the secant through the two), doubled while g
    keeps its sign (up to OVER_TRIES runs), within the bracket: a run near the root
    costs less than one at the bracket's far end (a release from the mudline creeps
    longest), and the bracket comes out narrow.
    """
    (h1, g1), (h2, g2) = bracket.tried[-2:]
    if (g1 < 0.0) != (g2 < 0.0):
        return          # the guesses bracket the root already
    below = g1 < 0.0
    near, far = ((h1, g1), (h2, g2)) if (h1 > h2) == below else ((h2, g2), (h1, g1))
    if near[0] == far[0] or (near[1] - far[1]) * (near[0] - far[0]) <= 0.0:
        return          # D_q rises with H: bounds that do not give no secant to follow
    slope = (near[1] - far[1]) / (math.sqrt(near[0]) - math.sqrt(far[0]))
    s, gs = math.sqrt(near[0]), near[1]
    factor = STEP_OVER
    for _ in range(OVER_TRIES):
        s_next = s - factor * gs / slope
        if not math.sqrt(bracket.a) < s_next < math.sqrt(bracket.b):
            return
        gh = g(s_next * s_next)
        if bracket.move(s_next * s_next, gh) != (-1 if below else 1):
            return      # over the root
        s, gs, factor = s_next, gh, 2.0 * factor


def prefix_root(quantile: DepthQuantile, depth: float, lo: float, hi: float) -> float:
    """
    Return H in [lo, hi] (m) where the prefix's D_q is ``depth`` (an end if none).

    A guess for the full ensemble, found in sqrt(H) (where D_q is nearer linear than in
    H, levelling off at the top) to a few cm of height.
    """
    f_lo, f_hi = quantile(lo, True) - depth, quantile(hi, True) - depth
    if f_lo >= 0.0:
        return lo
    if f_hi <= 0.0:
        return hi
    s_lo, s_hi = math.sqrt(lo), math.sqrt(hi)

    def height(s: float) -> float:
        return lo if s <= s_lo else hi if s >= s_hi else s * s

    s = brentq(lambda s: quantile(height(s), True) - depth, s_lo, s_hi, xtol=PREFIX_XTOL,
               rtol=1e-3)
    return height(s)
