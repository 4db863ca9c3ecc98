# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Integration of the equation of motion dd/dt = u, du/dt = a(d, u), with a stop event.

The method is the Dormand-Prince 5(4) pair with its 4th-order dense output, i.e. the
tableau and step control of scipy's ``RK45`` (whose coefficients are read from scipy, not
copied). It is written out for this two-state system in plain Python floats because
``solve_ivp`` spends tens of microseconds of array bookkeeping per step, more than the
whole right-hand side costs here; ``test_prediction`` checks both give the same solution.

Units: d in m (positive down), u in m/s, t in s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Sequence, TypeAlias

import numpy as np
from numpy.typing import ArrayLike

from anchor_predictor.physics.arrays import FloatArray
from anchor_predictor.physics.integrate import dopri
from anchor_predictor.physics.integrate.dopri import MAX_STEPS

_PL = dopri.P_ROWS
_P = dopri.P
_POWERS = np.arange(1, 5)
assert not any(_PL[1]), "_dense_coefficients relies on stage 2 having no dense weight"
# The tableau's entries as one flat tuple, unpacked once per step.
_TABLEAU = (*dopri.A_ROWS[1][:1], *dopri.A_ROWS[2][:2], *dopri.A_ROWS[3][:3],
            *dopri.A_ROWS[4][:4], *dopri.A_ROWS[5][:5], *dopri.B_ROW[:1],
            *dopri.B_ROW[2:6], *dopri.E_ROW[:1], *dopri.E_ROW[2:7])
# du/dt (m/s^2) at (d, u) on plain floats.
Acceleration: TypeAlias = Callable[[float, float], float]
# A step's 7 stage derivatives of (d, u), flat: (k1d, k1u, ..., k7d, k7u), 14 floats.
Stages: TypeAlias = tuple[float, ...]
# An event as the step loop reads it: (component, value, direction).
_Event: TypeAlias = tuple[int, float, int]


class NoStopError(RuntimeError):
    """The event (rest, or reaching the mudline) did not happen within the limits."""


@dataclass
class Trajectory:
    """
    Accepted steps of one integration and the event that ended it.

    ``t``, ``d``, ``u``, ``a`` hold the step boundaries (the last one is the event);
    ``stages`` holds each step's 7 stage derivatives of (d, u), flat, and ``h`` its full
    length: the
    dense output of step i is valid on [t[i], t[i] + h[i]], and the last step is cut
    short at the event.
    """

    t: list[float]
    d: list[float]
    u: list[float]
    a: list[float]
    stages: list[Stages]
    h: list[float]

    @property
    def t_end(self) -> float:
        return self.t[-1]

    def extend(self, other: "Trajectory") -> None:
        """Append a trajectory that starts where this one ends."""
        self.t += other.t[1:]
        self.d += other.d[1:]
        self.u += other.u[1:]
        self.a += other.a[1:]
        self.stages += other.stages
        self.h += other.h

    def state_in_step(self, j: int, x: float) -> tuple[float, float]:
        """Dense output (d, u) at fraction x of step j, in plain floats."""
        st, h = self.stages[j], self.h[j]
        return (self.d[j] + h * _dense_component(st, 0, x),
                self.u[j] + h * _dense_component(st, 1, x))

    def step_fraction_end(self, j: int) -> float:
        """Fraction of step j's full length that the trajectory uses (1 but at an event)."""
        return (self.t[j + 1] - self.t[j]) / self.h[j]

    def sample(self, times_s: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Dense output (d, u) at times within [t[0], t[-1]] (arrays, m and m/s)."""
        times = np.asarray(times_s, float)
        if len(self.t) == 1:
            return np.full_like(times, self.d[0]), np.full_like(times, self.u[0])
        t = np.array(self.t)
        idx = np.searchsorted(t, times, side="right") - 1
        np.clip(idx, 0, len(t) - 2, out=idx)
        h = np.array(self.h)[idx]
        x = (times - t[idx]) / h
        # einsum, not matmul: plain loops, no BLAS kernel choice in the last bits.
        q = np.einsum("skc,kj->scj", np.array(self.stages).reshape(-1, 7, 2), _P)
        inc = np.einsum("ncj,nj->nc", q[idx], x[:, None] ** _POWERS) * h[:, None]
        return np.array(self.d)[idx] + inc[:, 0], np.array(self.u)[idx] + inc[:, 1]


def _dense_coefficients(stages: Stages, comp: int) -> list[float]:
    """
    Q_j = sum_i k_i P_ij, j = 0..3: the dense output is y0 + h sum_j Q_j x^(j+1).

    (Row 1 of P is zero, as stage 2 has no weight in the solution.)
    """
    k1, _, k3, k4, k5, k6, k7 = stages[comp::2]
    p1, _, p3, p4, p5, p6, p7 = _PL
    return [k1 * p1[j] + k3 * p3[j] + k4 * p4[j] + k5 * p5[j] + k6 * p6[j] + k7 * p7[j]
            for j in range(4)]


def _dense_component(stages: Stages, comp: int, x: float) -> float:
    """Dense-output increment / h of one component at fraction x of a step."""
    q0, q1, q2, q3 = _dense_coefficients(stages, comp)
    return x * (q0 + x * (q1 + x * (q2 + x * q3)))


@dataclass(frozen=True)
class Crossing:
    """
    A crossing event of one state component.

    An event: state[component] (0 = d, 1 = u) crossing ``value`` in ``direction``
    (+1 rising, -1 falling).
    """

    component: int
    value: float
    direction: int


def integrate(acceleration: Acceleration, d0: float, u0: float,
              events: Sequence[Crossing], t_max: float, rtol: float = 1e-8,
              atol: tuple[float, float] = (1e-6, 1e-6), d_max: float = math.inf,
              t0: float = 0.0, first_step: float | None = None) -> tuple[Trajectory, int]:
    """
    Integrate from (d0, u0) at time t0 until the first of ``events`` (Crossings) occurs.

    The crossing is located on the dense output by Newton's method with a bisection
    safeguard and becomes the last point of the trajectory. Returns the trajectory and
    the index of the event that ended it. ``atol`` is (m, m/s). Raises NoStopError when
    t exceeds t_max or d exceeds d_max first.
    """
    a_fun = acceleration
    atol_d, atol_u = atol
    t, d, u = float(t0), float(d0), float(u0)
    a = a_fun(d, u)
    traj = Trajectory([t], [d], [u], [a], [], [])
    h = first_step if first_step else dopri.initial_step(a_fun, d, u, a, rtol, atol_d, atol_u)
    # Each step looks at every event: plain tuples, not attribute lookups.
    crossings = [(ev.component, ev.value, ev.direction) for ev in events]
    steps = 0
    while True:
        steps += 1
        _check_progress(t, d, u, h, steps, t_max, d_max)
        h, err, rejected, dn, un, an, stages = _accepted_step(a_fun, d, u, a, h, rtol,
                                                              atol_d, atol_u, t)
        traj.stages.append(stages)
        traj.h.append(h)
        index, x = _earliest_crossing(crossings, stages, d, u, dn, un, h)
        if index >= 0:
            comp, value = events[index].component, events[index].value
            dx = value if comp == 0 else d + h * _dense_component(stages, 0, x)
            ux = value if comp == 1 else u + h * _dense_component(stages, 1, x)
            _append_state(traj, t + x * h, dx, ux, a_fun(dx, ux))
            return traj, index
        t, d, u, a = t + h, dn, un, an
        _append_state(traj, t, d, u, a)
        h *= _growth(err, rejected)


def _append_state(traj: Trajectory, t: float, d: float, u: float, a: float) -> None:
    traj.t.append(t)
    traj.d.append(d)
    traj.u.append(u)
    traj.a.append(a)


def _check_progress(t: float, d: float, u: float, h: float, steps: int, t_max: float,
                    d_max: float) -> None:
    """Raise NoStopError past the limits, after too many steps or a collapsed step."""
    if t > t_max or d > d_max:
        raise NoStopError(f"no stop within t = {t_max:g} s, d = {d_max:g} m "
                          f"(reached t = {t:.3g} s, d = {d:.4g} m, u = {u:.4g} m/s)")
    if steps > MAX_STEPS or h < 10.0 * (math.nextafter(abs(t), math.inf) - abs(t)):
        raise NoStopError(f"the integration stalled (step {h:.3g} s after {steps - 1} "
                          f"steps at t = {t:.4g} s, d = {d:.4g} m, u = {u:.4g} m/s)")


def _growth(err: float, rejected: bool) -> float:
    """Factor on the step after an accepted one (after a rejection it may not grow)."""
    # Hairer, Norsett & Wanner II.4.
    factor = (dopri.MAX_FACTOR if err == 0.0
              else min(dopri.MAX_FACTOR, dopri.SAFETY * err ** dopri.ERR_EXP))
    return min(factor, 1.0) if rejected else factor


def _accepted_step(a_fun: Acceleration, d: float, u: float, a: float, h: float, rtol: float,
                   atol_d: float, atol_u: float, t: float
                   ) -> tuple[float, float, bool, float, float, float, Stages]:
    """
    Try steps from (d, u) until one passes the error test, shrinking h after each.

    Returns (h, err, rejected, d_new, u_new, a_new, stages), stages flat as
    (k1d, k1u, ..., k7d, k7u): a flat tuple converts to an array cheaply.
    """
    rejected = False
    while True:
        dn, un, an, err, stages = _try_step(a_fun, d, u, a, h, rtol, atol_d, atol_u)
        if err < 1.0:
            return h, err, rejected, dn, un, an, stages
        if not math.isfinite(err):
            raise NoStopError(f"the model's acceleration is not finite near t = {t:.4g} s,"
                              f" d = {d:.4g} m, u = {u:.4g} m/s")
        h *= max(dopri.MIN_FACTOR, dopri.SAFETY * err ** dopri.ERR_EXP)
        rejected = True


def _try_step(a_fun: Acceleration, d: float, u: float, a: float, h: float, rtol: float,
              atol_d: float, atol_u: float) -> tuple[float, float, float, float, Stages]:
    """One Dormand-Prince step of length h: (d_new, u_new, a_new, error norm, stages)."""
    (a21, a31, a32, a41, a42, a43, a51, a52, a53, a54, a61, a62, a63, a64, a65,
     b1, b3, b4, b5, b6, e1, e3, e4, e5, e6, e7) = _TABLEAU
    k1d, k1u = u, a
    d2, u2 = d + h * a21 * k1d, u + h * a21 * k1u
    k2d, k2u = u2, a_fun(d2, u2)
    d3 = d + h * (a31 * k1d + a32 * k2d)
    u3 = u + h * (a31 * k1u + a32 * k2u)
    k3d, k3u = u3, a_fun(d3, u3)
    d4 = d + h * (a41 * k1d + a42 * k2d + a43 * k3d)
    u4 = u + h * (a41 * k1u + a42 * k2u + a43 * k3u)
    k4d, k4u = u4, a_fun(d4, u4)
    d5 = d + h * (a51 * k1d + a52 * k2d + a53 * k3d + a54 * k4d)
    u5 = u + h * (a51 * k1u + a52 * k2u + a53 * k3u + a54 * k4u)
    k5d, k5u = u5, a_fun(d5, u5)
    d6 = d + h * (a61 * k1d + a62 * k2d + a63 * k3d + a64 * k4d + a65 * k5d)
    u6 = u + h * (a61 * k1u + a62 * k2u + a63 * k3u + a64 * k4u + a65 * k5u)
    k6d, k6u = u6, a_fun(d6, u6)
    dn = d + h * (b1 * k1d + b3 * k3d + b4 * k4d + b5 * k5d + b6 * k6d)
    un = u + h * (b1 * k1u + b3 * k3u + b4 * k4u + b5 * k5u + b6 * k6u)
    an = a_fun(dn, un)
    ed = h * (e1 * k1d + e3 * k3d + e4 * k4d + e5 * k5d + e6 * k6d + e7 * un)
    eu = h * (e1 * k1u + e3 * k3u + e4 * k4u + e5 * k5u + e6 * k6u + e7 * an)
    sd = atol_d + max(abs(d), abs(dn)) * rtol
    su = atol_u + max(abs(u), abs(un)) * rtol
    err = math.sqrt(((ed / sd) ** 2 + (eu / su) ** 2) / 2)
    stages = (k1d, k1u, k2d, k2u, k3d, k3u, k4d, k4u, k5d, k5u, k6d, k6u, un, an)
    return dn, un, an, err, stages


def _earliest_crossing(crossings: list[_Event], stages: Stages, d: float, u: float,
                       dn: float, un: float, h: float) -> tuple[int, float]:
    """
    (index, step fraction) of the earliest event crossed within the step; (-1, 2).

    ``crossings`` are the events as (component, value, direction) tuples.
    """
    index, x = -1, 2.0
    for i, (comp, value, sign) in enumerate(crossings):
        y_old = u if comp else d
        y_new = un if comp else dn
        if sign * (y_old - value) < 0.0 <= sign * (y_new - value):
            xi = _locate(stages, comp, value, y_old, h)
            if xi < x:
                index, x = i, xi
    return index, x


def _locate(stages: Stages, comp: int, value: float, y_old: float, h: float) -> float:
    """Fraction x in (0, 1] of the step where the dense output of comp equals value."""
    lo, hi = 0.0, 1.0
    f_lo = y_old - value
    x = 0.5
    q0, q1, q2, q3 = _dense_coefficients(stages, comp)
    for _ in range(60):
        f = y_old + h * x * (q0 + x * (q1 + x * (q2 + x * q3))) - value
        if abs(f) < 1e-14 * (1.0 + abs(value)) or hi - lo < 1e-15:
            return x
        if (f < 0.0) == (f_lo < 0.0):
            lo, f_lo = x, f
        else:
            hi = x
        # Newton step on the polynomial, kept inside the bracket.
        slope = h * (q0 + x * (2.0 * q1 + x * (3.0 * q2 + x * 4.0 * q3)))
        x_new = x - f / slope if slope != 0.0 else 0.5 * (lo + hi)
        x = x_new if lo < x_new < hi else 0.5 * (lo + hi)
    return x


def integrate_piecewise(acceleration: Acceleration, d0: float, u0: float, stop: Crossing,
                        breakpoints: Sequence[Crossing], t0: float = 0.0,
                        **options: Any) -> Trajectory:
    """
    Integrate until ``stop``, restarting at each of ``breakpoints`` on the way.

    Breakpoints are crossings where the right-hand side has a kink (a derivative
    jump); stepping across one costs rejected steps and accuracy, restarting on it
    costs nothing. Returns one trajectory from start to stop. The depth only grows
    before the stop (a rest, u falling through 0), so a rising depth breakpoint at or
    above the current depth is not looked at again.
    """
    events = _ahead([stop] + list(breakpoints), d0)
    traj, index = integrate(acceleration, d0, u0, events, t0=t0, **options)
    while index != 0:
        events = _ahead(events, traj.d[-1])
        piece, index = integrate(acceleration, traj.d[-1], traj.u[-1], events,
                                 t0=traj.t[-1], first_step=traj.h[-1], **options)
        traj.extend(piece)
    return traj


def _ahead(events: list[Crossing], depth_m: float) -> list[Crossing]:
    """Return the events but the rising depth crossings already passed (at or above depth_m, m)."""
    return [ev for ev in events
            if not (ev.component == 0 and ev.direction > 0 and ev.value <= depth_m)]
