# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Vectorised ensemble integrator: many parameter samples of one anchor at once, in numpy.

A second implementation of the physics of ``prediction`` (docs/model.md; Sharma 2019
(2.1), (2.11), (2.15)) for samples that differ only in soil and water coefficients. The
resistance coefficients of docs/model.md "Evaluating it fast" are linear in the soil
coefficients: the lithostatic, inertia and added-mass parts are proportional to the
density rho_s, and the strength parts C_n + C_s to the strength profile, per coefficient
(s_u0, k) and with the friction part times alpha, the whole times the strength scale:

    A_i = r_i A_0,  B_i = r_i B_0,  M_a,i = r_i M_a,0,   r_i = rho_i / rho_0,
    C_i = sum_b w_ib T_b,

the T_b being the tables of the nominal anchor with unit soil coefficients (built by
``resistance.PenetrationResistance``, the very splines the scalar path evaluates) and the
w_ib per-sample weights (``band`` computes them). Every right-hand side is then one
gather of the shared tables at each sample's depth and a few multiply-adds.

The soil phase is the scalar solver's Dormand-Prince 5(4) step, step control and events
(stop at u = 0, restarts at full embedment and at the rate-law threshold), applied to all
samples at once, each with its own step size. The water phase of the ensemble is the
closed form (``water.fall_per_drag``); the speed band comes from ``speed_band``.

Units: m, s, m/s, N, kg.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import RK45

from .event_location import dense_q as _dense_q, locate as _locate, poly as _poly
from .motion import MAX_STEPS
from .resistance import PenetrationResistance

_A = np.asarray(RK45.A, float)
_B = np.asarray(RK45.B, float)
_E = np.asarray(RK45.E, float)
_SAFETY, _MIN_FACTOR, _MAX_FACTOR, _ERR_EXP = 0.9, 0.2, 10.0, -0.2
_FIELDS = ("lithostatic", "inertia", "added_mass", "strength_normal", "friction")


@dataclass(frozen=True)
class RangePolys:
    """
    Coefficients of one resistance as piecewise cubics.

    The five coefficients of one resistance (in _FIELDS order) as piecewise cubics:
    ``entering`` (intervals, 4, 5) in s = sqrt(d) on the geometry table's intervals,
    ``deep`` (intervals, 4, 5) in d on the site-profile range [length, switch) (none for
    the linear profile) and, beyond, the affine ``value + slope (d - switch)``.
    """

    entering: np.ndarray
    deep: np.ndarray
    deep_start: float
    deep_step: float
    switch: float
    value: np.ndarray
    slope: np.ndarray

    def strength(self) -> "RangePolys":
        """Return the same ranges for C_n + C_s alone (a field axis of length 1)."""
        def tot(a):
            return a[..., 3:4] + a[..., 4:5]
        return RangePolys(tot(self.entering), tot(self.deep), self.deep_start,
                          self.deep_step, self.switch, tot(self.value), tot(self.slope))


def combine(polys: list, weights) -> "RangePolys":
    """sum_b weights[b] polys[b]: the tables of a linear combination (same ranges)."""
    first = polys[0]

    def total(name):
        return sum(w * getattr(p, name) for w, p in zip(weights, polys))
    return RangePolys(total("entering"), total("deep"), first.deep_start, first.deep_step,
                      first.switch, total("value"), total("slope"))


_RES_ORDER = ("lithostatic", "inertia", "strength_normal", "friction", "added_mass")


def range_polys(res: PenetrationResistance) -> RangePolys:
    """Return the coefficient tables of a resistance, as its scalar path evaluates them."""
    order = [_RES_ORDER.index(f) for f in _FIELDS]
    entering = np.moveaxis(res._spline.c, 0, 1)[:, :, order]
    switch = res.switch_depth
    if res._deep is not None:
        deep = np.moveaxis(res._deep.c, 0, 1)[:, :, order]
        knots = res._deep.x
        start, step = float(knots[0]), float(knots[1] - knots[0])
    else:
        deep, start, step = np.zeros((0, 4, len(_FIELDS))), switch, 1.0
    # Beyond: value0 + slope (h - h0), h = d - R/2; at d = switch + x.
    value0, slope = res._value0[order], res._slope[order]
    value = value0 + slope * (switch - res.half_radius - res._h0)
    return RangePolys(entering, deep, start, step, switch, value, slope)


class SoilTables:
    """
    Shared coefficient tables of the ensemble, as cubics on the nominal intervals.

    The shared coefficient tables: A, B, M_a of the nominal resistance (scaled per
    sample by the density ratio) and strength tables T_b (C_n + C_s combinations, weighted
    per sample), as cubics on the nominal tables' intervals: in s = sqrt(tip depth) while
    the anchor enters, in d on a site profile's range, and one last row for beyond, where
    each coefficient is affine in d (0 x^3 + 0 x^2 + slope x + value, x = d - switch).
    Every sample then costs one index, one gather and one Horner scheme whatever its depth.
    """

    def __init__(self, nominal: PenetrationResistance, strength: list):
        base = range_polys(nominal)
        parts = [base] + list(strength)

        def cat(name, axis):
            return np.concatenate([getattr(base, name)[..., :3]]
                                  + [getattr(p, name) for p in strength], axis=axis)

        value, slope = cat("value", 0), cat("slope", 0)
        zeros = np.zeros_like(slope)
        s_l = nominal.table.s_grid[-1]
        # Without a site profile the beyond row follows the entering rows in s: with
        # w = s - s_L, d - length = 2 s_L w + w^2 (one index rule for every depth).
        self.beyond_in_s = base.deep.shape[0] == 0
        beyond = (np.stack([zeros, slope, 2.0 * s_l * slope, value]) if self.beyond_in_s
                  else np.stack([zeros, zeros, slope, value]))[None]
        table = np.concatenate([cat("entering", 2), cat("deep", 2), beyond], axis=0)
        assert all(p.deep.shape[0] == base.deep.shape[0] for p in parts)
        self.fields = table.shape[2]
        # (power, field, interval): a gather per power gives contiguous (field, n) rows.
        self.coef = [np.ascontiguousarray(table[:, k, :].T) for k in range(4)]
        self.panels = nominal.table.panels
        self.ds = nominal.table.s_grid[-1] / self.panels
        self.deep_rows = base.deep.shape[0]
        self.deep_start, self.deep_step = base.deep_start, base.deep_step
        self.switch = base.switch
        self.length = nominal.length
        self.reference_speed = nominal.reference_speed
        p = nominal.params
        self.mass, self.weight = p.anchor_mass, p.anchor_mass * p.gravity


@dataclass
class SoilRun:
    """
    Result of :func:`integrate_soil`, per sample.

    Result of :func:`integrate_soil`, per sample: final depth (m), time of rest (s),
    failed (bool), and the accepted step ends (sample id, d, u, du/dt) in time order.
    """

    final_depth: np.ndarray
    time_to_rest: np.ndarray
    failed: np.ndarray
    points: tuple


def acceleration(tables: SoilTables, density_ratio, strength_weights, rate_parameter,
                 d, u):
    """
    Return du/dt (m/s^2) of samples at (d, u), Sharma (2019) (2.1) and (2.11).

    du/dt (m/s^2) of samples at (d, u) (arrays; the weights are the samples' rows):
    (2.1) as (m + M_a) du/dt = m g - N_0 with R_f of (2.11).
    """
    t = tables
    s = np.maximum(d, 0.0)
    np.sqrt(s, out=s)
    if t.beyond_in_s:
        # Row i covers s in [i ds, (i + 1) ds); row ``panels`` all of s >= s_L.
        i = np.minimum((s * (1.0 / t.ds)).astype(np.intp), t.panels)
        x = s - i * t.ds
        return _evaluate(t, i, x, density_ratio, strength_weights, rate_parameter, u)
    # Rows: [0, panels) entering (x in s), then the profile range (x in d), then beyond.
    i = np.minimum((s * (1.0 / t.ds)).astype(np.intp), t.panels - 1)
    x = s - i * t.ds
    beyond = d >= t.switch
    if t.deep_rows:
        deep = (d >= t.length) & ~beyond
        j = np.clip(((d - t.deep_start) * (1.0 / t.deep_step)).astype(np.intp), 0,
                    t.deep_rows - 1)
        i = np.where(deep, t.panels + j, i)
        x = np.where(deep, d - (t.deep_start + j * t.deep_step), x)
    i = np.where(beyond, t.panels + t.deep_rows, i)
    x = np.where(beyond, d - t.switch, x)
    return _evaluate(t, i, x, density_ratio, strength_weights, rate_parameter, u)


def _evaluate(t: SoilTables, i, x, density_ratio, strength_weights, rate_parameter, u):
    """du/dt from the table rows i at the local coordinates x (see acceleration)."""
    c0, c1, c2, c3 = t.coef
    # Horner in place: temporaries of (fields, n) cost more than the arithmetic. The rows
    # i are in range by construction, and take's "wrap" mode skips the bounds check
    # (about 40 % of the gather's time).
    v = c0.take(i, axis=1, mode="wrap")
    w = np.empty_like(v)
    for c in (c1, c2, c3):
        v *= x
        v += c.take(i, axis=1, out=w, mode="wrap")
    # strength_weights is (tables, n): one multiply-add per table.
    strength = v[3] * strength_weights[0]
    for b in range(1, len(strength_weights)):
        strength += v[3 + b] * strength_weights[b]
    u_ref = t.reference_speed
    rf = np.maximum(u * (1.0 / u_ref), 1.0)
    np.log(rf, out=rf)
    rf *= rate_parameter
    rf += 1.0
    rf *= strength
    num = v[1] * (u * u)
    num += v[0]
    num *= density_ratio
    num += rf
    den = v[2] * density_ratio
    den += t.mass
    # -(num - W) / den, the negation folded into the subtraction (the same numbers).
    np.subtract(t.weight, num, out=num)
    num /= den
    return num


def integrate_soil(tables: SoilTables, density_ratio, strength_weights, rate_parameter,
                   d0, u0, t0, *, rtol: float, atol: tuple, t_max, d_max,
                   record=None) -> SoilRun:
    """
    Integrate every sample from (d0, u0) at t0 (arrays) to rest; see the module doc.

    Per sample: the density ratio, the weights of the strength tables (n, F - 3) and
    lambda; atol is (depth m, speed m/s), the speed's a number or one per sample; t_max
    and d_max are absolute limits; only samples 0 .. record - 1 (all if None) have their
    step ends recorded. A sample that exceeds one, stalls or
    turns non-finite is marked failed (its final values are NaN).
    """
    n = len(d0)
    final_d, final_t = np.full(n, np.nan), np.full(n, np.nan)
    failed = np.zeros(n, bool)
    ids = np.arange(n)
    t = np.array(t0, float)
    d = np.array(d0, float)
    u = np.array(u0, float)
    wr = np.array(density_ratio, float)
    ws = np.ascontiguousarray(np.asarray(strength_weights, float).T)  # (tables, n)
    lam = np.array(rate_parameter, float)
    t_max, d_max = np.array(t_max, float), np.array(d_max, float)
    atol_d, atol_u = atol
    atol_u = np.array(np.broadcast_to(np.asarray(atol_u, float), (n,)))

    def rhs(dd, uu, sel=slice(None)):
        return acceleration(tables, wr[sel], ws[:, sel], lam[sel], dd, uu)

    a = rhs(d, u)
    record = n if record is None else int(record)
    rec = [(ids[:record], d[:record].copy(), u[:record].copy(), a[:record].copy())]
    # At rest where the static resistance carries the weight: it stays there.
    rest = (u == 0.0) & (a <= 0.0)
    final_d[rest], final_t[rest] = d[rest], t[rest]
    keep = ~rest
    ids, t, d, u, a, wr, lam, t_max, d_max, atol_u = (
        x[keep] for x in (ids, t, d, u, a, wr, lam, t_max, d_max, atol_u))
    ws = ws[:, keep]
    h = _initial_step(rhs, d, u, a, rtol, atol_d, atol_u)
    rejected = np.zeros(len(ids), bool)
    steps = 0
    length, u_ref = tables.length, tables.reference_speed
    # Events (component, value, direction), as prediction's: index 0 (rest) ends it; the
    # others are the kinks where the scalar path restarts (full embedment, rate law).
    events = ((1, 0.0, -1), (0, length, +1), (1, u_ref, +1), (1, u_ref, -1))
    if tables.switch > length:
        # A site profile: the tail passes its last point, the tables end (C11).
        events += ((0, tables.switch, +1),)
    A, B, E = _A, _B, _E
    y = np.stack([d, u])               # (2, n): depth and speed
    scale0 = np.stack([np.full(len(ids), float(atol_d)), atol_u])
    while len(ids):
        steps += 1
        bad = (t > t_max) | (y[0] > d_max)
        if steps % 16 == 0:
            # A collapsed step (checked now and then: it takes many steps to get there).
            bad |= h < 10.0 * np.spacing(np.abs(t))
        if steps > MAX_STEPS:
            bad[:] = True
        n_act = len(ids)
        # Stages k[j] = (dd/dt, du/dt) = (u, a), flat (7, 2 n) for one matmul per stage.
        k = np.empty((7, 2, n_act))
        k[0, 0], k[0, 1] = y[1], a
        kf = k.reshape(7, 2 * n_act)
        for j in range(1, 6):
            yj = (A[j, :j] @ kf[:j]).reshape(2, n_act)
            yj *= h
            yj += y
            k[j, 0], k[j, 1] = yj[1], rhs(yj[0], yj[1])
        yn = (B @ kf[:6]).reshape(2, n_act)
        yn *= h
        yn += y
        an = rhs(yn[0], yn[1])
        k[6, 0], k[6, 1] = yn[1], an
        sc = np.maximum(np.abs(y), np.abs(yn))
        sc *= rtol
        sc += scale0
        ratio = (E @ kf).reshape(2, n_act)
        ratio *= h
        ratio /= sc
        ratio *= ratio
        err = np.sqrt(0.5 * (ratio[0] + ratio[1]))
        bad |= ~np.isfinite(err)
        ok = (err < 1.0) & ~bad
        with np.errstate(divide="ignore"):
            factor = _SAFETY * err ** _ERR_EXP
        # Rejected: shrink; accepted: grow, but not right after a rejection.
        # (err = 0 gives factor inf, so grow the maximum.) In place: same values, fewer
        # temporaries.
        grow = np.minimum(factor, _MAX_FACTOR)
        np.minimum(grow, 1.0, out=grow, where=rejected)
        h_next = np.maximum(factor, _MIN_FACTOR)
        np.copyto(h_next, grow, where=ok)
        h_next *= h
        rejected = ~ok
        # Events within the accepted steps: the earliest ends the step at the crossing.
        xev, which = None, None
        for e, (comp, value, sign) in enumerate(events):
            y_old, y_new = y[comp], yn[comp]
            # sign (y_old - value) < 0 <= sign (y_new - value), as motion.integrate.
            hit = ((y_old < value) & (y_new >= value) if sign > 0
                   else (y_old > value) & (y_new <= value))
            hit &= ok
            if not hit.any():
                continue
            if xev is None:
                xev, which = np.full(n_act, 2.0), np.full(n_act, -1)
            sel = np.flatnonzero(hit)
            x = _locate(_dense_q(k[:, comp, sel]), y_old[sel], value, h[sel],
                        y_new[sel])
            better = x < xev[sel]
            xev[sel[better]] = x[better]
            which[sel[better]] = e
        crossing = None
        if which is not None:
            # The state at the crossing, on the step's dense output (from the old state).
            sel = np.flatnonzero(which >= 0)
            x, he, ev = xev[sel], h[sel], which[sel]
            de = y[0, sel] + he * _poly(_dense_q(k[:, 0, sel]), x)
            ue = y[1, sel] + he * _poly(_dense_q(k[:, 1, sel]), x)
            for e, (comp, value, _) in enumerate(events):
                m = ev == e
                if comp == 0:
                    de[m] = value
                else:
                    ue[m] = value
            crossing = (sel, t[sel] + x * he, de, ue, rhs(de, ue, sel), he, ev)
        # Accepted steps move on; the few rejected ones keep their state.
        kept = np.flatnonzero(~ok)
        t_old, y_old, a_old = t[kept], y[:, kept], a[kept]
        t = t + h
        y, a = yn, an
        t[kept], y[:, kept], a[kept] = t_old, y_old, a_old
        stop = None
        if crossing is not None:
            sel, te, de, ue, ae, he, ev = crossing
            t[sel], y[0, sel], y[1, sel], a[sel] = te, de, ue, ae
            h_next[sel] = he  # the scalar path restarts with the full step
            stop = np.zeros(n_act, bool)
            stop[sel[ev == 0]] = True
        h = h_next
        # ids stay in increasing order: the recorded samples are a prefix.
        acc = np.flatnonzero(ok[:np.searchsorted(ids, record)])
        rec.append((ids[acc], y[0, acc], y[1, acc], a[acc]))
        done = bad if stop is None else (stop | bad)
        if stop is not None:
            final_d[ids[stop]], final_t[ids[stop]] = y[0, stop], t[stop]
        failed[ids[bad]] = True
        if done.any():
            keep = ~done
            ids, t, a, h, rejected, wr, lam, t_max, d_max = (
                x[keep] for x in (ids, t, a, h, rejected, wr, lam, t_max, d_max))
            y, ws, scale0 = y[:, keep], ws[:, keep], scale0[:, keep]
    points = tuple(np.concatenate(col) for col in zip(*rec))
    return SoilRun(final_d, final_t, failed, points)


def _initial_step(rhs, d, u, a, rtol, atol_d, atol_u):
    """First step sizes (Hairer, Norsett & Wanner; motion._initial_step per sample)."""
    sd, su = atol_d + np.abs(d) * rtol, atol_u + np.abs(u) * rtol
    n0 = np.sqrt(((d / sd) ** 2 + (u / su) ** 2) / 2)
    n1 = np.sqrt(((u / sd) ** 2 + (a / su) ** 2) / 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        h0 = np.where((n0 < 1e-5) | (n1 < 1e-5), 1e-6, 0.01 * n0 / n1)
    a1 = rhs(d + h0 * u, u + h0 * a)
    n2 = np.sqrt((((u + h0 * a) - u) / sd) ** 2 / 2 + ((a1 - a) / su) ** 2 / 2) / h0
    big = np.maximum(n1, n2)
    with np.errstate(divide="ignore"):
        h1 = np.where(big <= 1e-15, np.maximum(1e-6, h0 * 1e-3),
                      (0.01 / np.maximum(big, 1e-300)) ** 0.2)
    return np.minimum(100 * h0, h1)
