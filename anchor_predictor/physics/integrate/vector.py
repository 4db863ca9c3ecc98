# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The ensemble's soil phase: every sample from its start state to rest, at once.

The scalar solver's Dormand-Prince 5(4) step, step control and events (``dopri``; stop
at u = 0, restarts at the kinks of ``contract.EnsembleTables.events``, the model's
``Resistance.soil_events``), applied to all samples in numpy, each with its own step
size, on the right-hand side ``contract.EnsembleTables.acceleration`` of the parameter
set's model (the paper's: ``models.sharma2019.tables``, Sharma 2019 (2.1), (2.11),
(2.15) as docs/model.md).

Units: m, s, m/s.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, TypeAlias

import numpy as np

from anchor_predictor.physics.arrays import BoolArray, FloatArray, IntArray
from anchor_predictor.physics.integrate import balance, creep, dopri, step_checks
from anchor_predictor.physics.integrate.contract import EnsembleTables
from anchor_predictor.physics.integrate.events import (dense_q as _dense_q, locate as _locate,
                                                       poly as _poly)


@dataclass
class SoilRun:
    """
    Result of :func:`integrate_soil`, per sample.

    Final depth (m), time of rest (s), failed (bool), and the accepted step ends
    (sample id, d, u, du/dt) in time order.
    """

    final_depth: FloatArray
    time_to_rest: FloatArray
    failed: BoolArray
    points: tuple[IntArray | FloatArray, ...]  # (sample ids, d, u, du/dt)
    # Stopped by ``watch`` (integrate_soil): the samples still moving then (ids) and their
    # depths (m), lower bounds of their final depths (None: every sample ran to its end).
    moving: tuple[IntArray, FloatArray] | None = None
    # m, per sample: where a failed one was when it was failed (a depth its trajectory
    # reached, or on a balance path, would reach); NaN for the others.
    failure_depth: FloatArray | None = None


@dataclass(frozen=True)
class SampleSoil:
    """The per-sample coefficients of the right-hand side (one row per sample)."""

    density_ratio: FloatArray     # rho_i / rho_0 (the density tables' weight)
    strength_weights: FloatArray  # (n, strength tables): weights w_ib
    rate_parameter: FloatArray    # lambda of (2.11), or beta of the power law (C20)
    fin_weights: FloatArray | None = None  # (n, 2 J): of the fins' unit terms (C12)


@dataclass(frozen=True)
class SoilStart:
    """Start states of the samples: tip depth d (m), downward speed u (m/s), time t (s)."""

    depth: FloatArray
    speed: FloatArray
    time: FloatArray


@dataclass(frozen=True)
class Limits:
    """
    Tolerances and limits of the integration.

    ``atol_speed`` is a number or one per sample; ``t_max`` (s) and ``d_max`` (m) are
    absolute, per sample; only samples 0 .. record - 1 (all if None) have their step
    ends recorded.
    """

    rtol: float
    atol_depth: float
    atol_speed: float | FloatArray
    t_max: float | FloatArray
    d_max: float | FloatArray
    record: int | None = None


class _Active:
    """The samples still moving: their states, step sizes and coefficients, in id order."""

    def __init__(self, tables: EnsembleTables, soil: SampleSoil, start: SoilStart,
                 limits: Limits) -> None:
        n = len(start.depth)
        self.tables = tables
        self.ids = np.arange(n)
        self.t: FloatArray = np.array(start.time, float)
        self.d: FloatArray = np.array(start.depth, float)
        self.u: FloatArray = np.array(start.speed, float)
        self.wr: FloatArray = np.array(soil.density_ratio, float)
        self.ws: FloatArray = np.ascontiguousarray(np.asarray(soil.strength_weights, float).T)
        self.lam: FloatArray = np.array(soil.rate_parameter, float)
        self.wf: FloatArray | None = (
            None if soil.fin_weights is None
            else np.ascontiguousarray(np.asarray(soil.fin_weights, float).T))
        self.t_max: FloatArray = np.array(limits.t_max, float)
        self.d_max: FloatArray = np.array(limits.d_max, float)
        self.atol_u: FloatArray = np.array(
            np.broadcast_to(np.asarray(limits.atol_speed, float), (n,)))
        self.kinks: FloatArray = creep.depth_kinks(tables)
        self.a = self.rhs(self.d, self.u)

    def rhs(self, dd: FloatArray, uu: FloatArray, sel: slice | IntArray = slice(None)
            ) -> FloatArray:
        """du/dt of the samples ``sel`` at (dd, uu)."""
        # The soil model's own right-hand side (contract.EnsembleSoil.tables).
        return self.tables.acceleration(self.wr[sel], self.ws[:, sel], self.lam[sel], dd, uu,
                                        None if self.wf is None else self.wf[:, sel])

    def drop_resting(self, final_d: FloatArray, final_t: FloatArray) -> None:
        """Remove the samples at rest where the static resistance carries the weight."""
        rest = (self.u == 0.0) & (self.a <= 0.0)
        final_d[self.ids[rest]], final_t[self.ids[rest]] = self.d[rest], self.t[rest]
        keep = ~rest
        for name in ("ids", "t", "d", "u", "a", "wr", "lam", "t_max", "d_max", "atol_u"):
            setattr(self, name, getattr(self, name)[keep])
        self._keep_columns(keep)

    def start_stepping(self, limits: Limits) -> None:
        """First step sizes, the state as (2, n) (depth, speed) and the absolute scales."""
        self.h = dopri.initial_step(self.rhs, self.d, self.u, self.a, limits.rtol,
                                    limits.atol_depth, self.atol_u)
        self.rejected: BoolArray = np.zeros(len(self.ids), bool)
        self.y = np.stack([self.d, self.u])
        self.scale0 = np.stack([np.full(len(self.ids), float(limits.atol_depth)),
                                self.atol_u])

    def keep(self, keep: BoolArray) -> None:
        """Keep only the samples where ``keep`` holds."""
        for name in ("ids", "t", "a", "h", "rejected", "wr", "lam", "t_max", "d_max"):
            setattr(self, name, getattr(self, name)[keep])
        self.y, self.scale0 = self.y[:, keep], self.scale0[:, keep]
        self._keep_columns(keep)

    def _keep_columns(self, keep: BoolArray) -> None:
        """Keep the per-sample columns of the weights where ``keep`` holds."""
        self.ws = self.ws[:, keep]
        if self.wf is not None:
            self.wf = self.wf[:, keep]


# Looks at a run (final depths m, failed, moving ids, their depths m); True stops it.
Watch: TypeAlias = Callable[[FloatArray, BoolArray, IntArray, FloatArray], bool]
# How often (steps) ``watch`` looks at the run: often enough to stop soon after it may,
# rarely enough that its sorting costs little beside the steps.
WATCH_EVERY = 16


def integrate_soil(tables: EnsembleTables, soil: SampleSoil, start: SoilStart,
                   limits: Limits, watch: Watch | None = None) -> SoilRun:
    """
    Integrate every sample from its start state to rest; see the module doc.

    A sample that exceeds a limit, stalls or turns non-finite is marked failed (its
    final values are NaN). ``watch(final_depth, failed, ids, depths)``, called every
    WATCH_EVERY steps with the samples still moving (ids, depths), may stop the run
    early by returning True: the samples already done are exactly those of a full run
    (each sample's steps are its own), the others are left NaN, not failed, and listed
    in ``moving``.
    """
    n = len(start.depth)
    final_d, final_t = np.full(n, np.nan), np.full(n, np.nan)
    failed = np.zeros(n, bool)
    failure_d = np.full(n, np.nan)
    act = _Active(tables, soil, start, limits)
    record = n if limits.record is None else int(limits.record)
    rec = [(act.ids[:record], act.d[:record].copy(), act.u[:record].copy(),
            act.a[:record].copy())]
    act.drop_resting(final_d, final_t)
    act.start_stepping(limits)
    steps = 0
    while len(act.ids):
        steps += 1
        # On the rate law's balance: along it at once (docs/model.md C19).
        path_failed = _follow_balances(act, rec, record) if creep.check_due(steps) \
            else None
        bad = _out_of_bounds(act, steps)
        if path_failed is not None:
            bad |= path_failed
        k, yn, an = _stages(act)
        err = _error_norm(act, k, yn, limits.rtol)
        bad |= ~np.isfinite(err)
        if steps > creep.CHECK_EVERY:     # only where a band's samples have come to rest
            err[step_checks.inconsistent(act.a, act.y[1], act.h, yn[1], an)] = \
                step_checks.REJECTED
        ok = (err < 1.0) & ~bad
        h_next = _next_steps(err, ok, act.rejected, act.h)
        act.rejected = ~ok
        crossing = step_checks.without_false_rests(_crossings(act, k, yn, ok), ok,
                                                   act.rejected, act.h, h_next)
        stop = _advance(act, yn, an, ok, crossing, h_next)
        # ids stay in increasing order: the recorded samples are a prefix.
        acc = np.flatnonzero(ok[:np.searchsorted(act.ids, record)])
        rec.append((act.ids[acc], act.y[0, acc], act.y[1, acc], act.a[acc]))
        done = bad if stop is None else (stop | bad)
        if stop is not None:
            final_d[act.ids[stop]], final_t[act.ids[stop]] = act.y[0, stop], act.t[stop]
        failed[act.ids[bad]] = True
        failure_d[act.ids[bad]] = act.y[0, bad]
        if done.any():
            act.keep(~done)
        if watch is not None and steps % WATCH_EVERY == 0 and len(act.ids) \
                and watch(final_d, failed, act.ids, act.y[0]):
            points = tuple(np.concatenate(col) for col in zip(*rec))
            return SoilRun(final_d, final_t, failed, points, (act.ids.copy(), act.y[0].copy()),
                           failure_d)
    points = tuple(np.concatenate(col) for col in zip(*rec))
    return SoilRun(final_d, final_t, failed, points, failure_depth=failure_d)


# The recorded step ends of integrate_soil: (sample ids, d, u, du/dt).
_Record: TypeAlias = list[tuple[IntArray, FloatArray, FloatArray, FloatArray]]


def _follow_balances(act: _Active, rec: _Record, record: int) -> BoolArray:
    """
    Move the samples on their balance to the ends of their paths (``balance.follow``).

    Their path points join the record (``rec``) for those below ``record``; returns the
    samples whose path passed their t_max (failed).
    """
    moves = balance.follow(act.rhs, act.t, act.y[0], act.y[1], act.t_max, act.kinks,
                           act.tables.reference_speed)
    failed = np.zeros(len(act.ids), bool)
    if not len(moves.rows):
        return failed
    rows = moves.rows
    act.t[rows], act.y[0, rows], act.y[1, rows] = moves.time, moves.depth, moves.speed
    act.a[rows] = act.rhs(moves.depth, moves.speed, rows)
    act.rejected[rows] = False
    failed[rows[moves.failed]] = True
    path_rows, d, u, a = moves.points
    shown = act.ids[path_rows] < record
    rec.append((act.ids[path_rows][shown], d[shown], u[shown], a[shown]))
    return failed


def _out_of_bounds(act: _Active, steps: int) -> BoolArray:
    """Return the samples past their limits, or (checked now and then) with a collapsed step."""
    bad: BoolArray = (act.t > act.t_max) | (act.y[0] > act.d_max)
    if steps % 16 == 0:
        # It takes many steps for a step to collapse.
        bad |= act.h < 10.0 * np.spacing(np.abs(act.t))
    if creep.check_due(steps):
        # Creeping at the rate law's threshold: no rest before t_max (docs/model.md C18;
        # t_max, not the steps left: the balance's paths, C19, take it on).
        bad |= creep.cannot_rest(act.rhs, act.t, act.y[0], act.y[1], act.t_max, act.kinks)
    if steps > dopri.MAX_STEPS:
        bad[:] = True
    return bad


def _stages(act: _Active) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Stages k (7, 2, n) of (dd/dt, du/dt) = (u, a), the new state (2, n) and its du/dt."""
    y, h = act.y, act.h
    n_act = len(act.ids)
    # Flat (7, 2 n) for one matmul per stage.
    k = np.empty((7, 2, n_act))
    k[0, 0], k[0, 1] = y[1], act.a
    kf = k.reshape(7, 2 * n_act)
    for j in range(1, 6):
        yj = (dopri.A[j, :j] @ kf[:j]).reshape(2, n_act)
        yj *= h
        yj += y
        k[j, 0], k[j, 1] = yj[1], act.rhs(yj[0], yj[1])
    yn = (dopri.B @ kf[:6]).reshape(2, n_act)
    yn *= h
    yn += y
    an = act.rhs(yn[0], yn[1])
    k[6, 0], k[6, 1] = yn[1], an
    return k, yn, an


def _error_norm(act: _Active, k: FloatArray, yn: FloatArray, rtol: float) -> FloatArray:
    """Return the error estimate of each sample's step, in units of its tolerance."""
    n_act = len(act.ids)
    sc = np.maximum(np.abs(act.y), np.abs(yn))
    sc *= rtol
    sc += act.scale0
    ratio = (dopri.E @ k.reshape(7, 2 * n_act)).reshape(2, n_act)
    ratio *= act.h
    ratio /= sc
    ratio *= ratio
    norm: FloatArray = np.sqrt(0.5 * (ratio[0] + ratio[1]))
    return norm


def _next_steps(err: FloatArray, ok: BoolArray, rejected: BoolArray, h: FloatArray
                ) -> FloatArray:
    """Rejected: shrink; accepted: grow, but not right after a rejection."""
    with np.errstate(divide="ignore"):
        factor = dopri.SAFETY * err ** dopri.ERR_EXP
    # (err = 0 gives factor inf, so grow the maximum.) In place: same values, fewer
    # temporaries.
    grow = np.minimum(factor, dopri.MAX_FACTOR)
    np.minimum(grow, 1.0, out=grow, where=rejected)
    h_next = np.maximum(factor, dopri.MIN_FACTOR)
    np.copyto(h_next, grow, where=ok)
    h_next *= h
    return h_next


def _crossings(act: _Active, k: FloatArray, yn: FloatArray, ok: BoolArray
               ) -> step_checks.Crossings | None:
    """
    Return the earliest event crossed within each accepted step, or None if there is none.

    (samples, time, d, u, du/dt, step, event index) of the crossings, the state on the
    step's dense output (from the old state), the event's own component exact.
    """
    y, h = act.y, act.h
    n_act = len(act.ids)
    events = act.tables.events
    xev: FloatArray | None = None
    which: IntArray | None = None
    for e, event in enumerate(events):
        comp, value = event.component, event.value
        y_old, y_new = y[comp], yn[comp]
        # sign (y_old - value) < 0 <= sign (y_new - value), as scalar.integrate.
        hit = ((y_old < value) & (y_new >= value) if event.direction > 0
               else (y_old > value) & (y_new <= value))
        hit &= ok
        if not hit.any():
            continue
        if xev is None or which is None:  # (both are set at once)
            xev, which = np.full(n_act, 2.0), np.full(n_act, -1)
        sel = np.flatnonzero(hit)
        x = _locate(_dense_q(k[:, comp, sel]), y_old[sel], value, h[sel], y_new[sel])
        better = x < xev[sel]
        xev[sel[better]] = x[better]
        which[sel[better]] = e
    if which is None or xev is None:
        return None
    sel = np.flatnonzero(which >= 0)
    x, he, ev = xev[sel], h[sel], which[sel]
    de = y[0, sel] + he * _poly(_dense_q(k[:, 0, sel]), x)
    ue = y[1, sel] + he * _poly(_dense_q(k[:, 1, sel]), x)
    for e, event in enumerate(events):
        m = ev == e
        if event.component == 0:
            de[m] = event.value
        else:
            ue[m] = event.value
    return sel, act.t[sel] + x * he, de, ue, act.rhs(de, ue, sel), he, ev


def _advance(act: _Active, yn: FloatArray, an: FloatArray, ok: BoolArray,
             crossing: step_checks.Crossings | None, h_next: FloatArray) -> BoolArray | None:
    """Move accepted steps on (to the crossing where there is one); the samples at rest."""
    # The few rejected ones keep their state.
    kept = np.flatnonzero(~ok)
    t_old, y_old, a_old = act.t[kept], act.y[:, kept], act.a[kept]
    t = act.t + act.h
    y, a = yn, an
    t[kept], y[:, kept], a[kept] = t_old, y_old, a_old
    stop = None
    if crossing is not None:
        sel, te, de, ue, ae, he, ev = crossing
        t[sel], y[0, sel], y[1, sel], a[sel] = te, de, ue, ae
        h_next[sel] = he  # the scalar path restarts with the full step
        stop = np.zeros(len(act.ids), bool)
        # Event 0 is the rest (u falling through 0).
        stop[sel[ev == 0]] = True
    act.t, act.y, act.a, act.h = t, y, a, h_next
    return stop
