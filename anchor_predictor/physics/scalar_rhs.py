# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The scalar path's right-hand side: du/dt(d, u) of Sharma (2019) (2.1) on plain floats.

(m + M_a) du/dt = m g - N_0 with N_0 = A + B u^2 + R_f (C_n + C_s) (docs/model.md
"Evaluating it fast"), the coefficients read from the cubic splines of
``resistance.PenetrationResistance`` by hand (one index, four Horner polynomials), R_f of
(2.11) with ``soil.rate_law`` (C13) and the fins' force (C12) added to C_n + C_s. Units:
m, s, kg, N.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


def per_interval(c, column):
    """
    Return the spline coefficients per field and interval, as plain floats.

    (4, intervals, field) -> (lithostatic, inertia, added mass, strength + friction),
    each a list over intervals of (c0, c1, c2, c3), value = ((c0 t + c1) t + c2) t + c3.
    """
    def one(poly):
        return list(zip(*poly.tolist()))
    fields = ("lithostatic", "inertia", "added_mass")
    return tuple([one(c[:, :, column[f]]) for f in fields]
                 + [one(c[:, :, column["strength_normal"]] + c[:, :, column["friction"]])])


@dataclass(frozen=True)
class ScalarTables:
    """What the scalar right-hand side evaluates, in plain floats (SI units)."""

    entering: tuple     # per_interval of the splines in s = sqrt(d), d < length
    panels: int         # intervals of ``entering``
    ds: float           # their width in s (m^0.5)
    deep: tuple         # per_interval of the profile-range splines in d (or empty)
    d_step: float       # their width in d (m)
    beyond: tuple       # A(h0), dA/dh, C(h0), dC/dh, B, M_a, h0 (C = C_n + C_s)
    length: float       # overall length (m): full embedment
    half_radius: float  # R/2 (m): h = d - R/2
    switch: float       # start of the affine range (m)
    mass: float         # m (kg)
    weight: float       # m g (N)
    rate_parameter: float   # lambda of (2.11)
    reference_speed: float  # 2 R gamma_dot_ref (m/s)
    rate_law: str           # soil.rate_law: 'ln' or 'log10' (docs/model.md C13)
    fins: object            # fins.Fins, or None (docs/model.md C12)


def acceleration(tab: ScalarTables):
    """
    Return du/dt(d, u) of (2.1) as (m + M_a) du/dt = m g - N_0 on plain floats.

    Every lookup is bound to a local, since this runs several hundred times per
    prediction.
    """
    lith, inertia, added, total = tab.entering
    d_lith, d_inertia, d_added, d_total = tab.deep
    panels, ds, d_step = tab.panels, tab.ds, tab.d_step
    inv_ds, d_intervals = 1.0 / ds, len(d_lith)
    inv_d_step = 1.0 / d_step
    lith0, lith1, tot0, tot1, inertia_full, added_full, h0 = tab.beyond
    length, half_radius, switch = tab.length, tab.half_radius, tab.switch
    m, weight, lam = tab.mass, tab.weight, tab.rate_parameter
    u_ref = tab.reference_speed
    inv_u_ref = 1.0 / u_ref
    sqrt, log = math.sqrt, (math.log if tab.rate_law == "ln" else math.log10)
    fins = None if tab.fins is None else tab.fins.scalar_force()
    if fins is not None:
        tot0, tot1 = _with_fins(fins, tab, tot0, tot1)

    def acceleration(d, u):
        if d < length:
            if d > 0.0:
                s = sqrt(d)
                i = int(s * inv_ds)
                if i >= panels:
                    i = panels - 1
                w = s - i * ds
                p0, p1, p2, p3 = lith[i]
                a = ((p0 * w + p1) * w + p2) * w + p3
                p0, p1, p2, p3 = inertia[i]
                b = ((p0 * w + p1) * w + p2) * w + p3
                p0, p1, p2, p3 = total[i]
                c = ((p0 * w + p1) * w + p2) * w + p3
                p0, p1, p2, p3 = added[i]
                ma = ((p0 * w + p1) * w + p2) * w + p3
                if fins is not None:
                    c += fins(d)
            else:
                a = b = c = ma = 0.0
        elif d < switch:
            x = d - length
            i = int(x * inv_d_step)
            if i >= d_intervals:
                i = d_intervals - 1
            w = x - i * d_step
            p0, p1, p2, p3 = d_lith[i]
            a = ((p0 * w + p1) * w + p2) * w + p3
            p0, p1, p2, p3 = d_inertia[i]
            b = ((p0 * w + p1) * w + p2) * w + p3
            p0, p1, p2, p3 = d_total[i]
            c = ((p0 * w + p1) * w + p2) * w + p3
            p0, p1, p2, p3 = d_added[i]
            ma = ((p0 * w + p1) * w + p2) * w + p3
            if fins is not None:
                c += fins(d)
        else:
            h = d - half_radius - h0
            a = lith0 + lith1 * h
            b = inertia_full
            c = tot0 + tot1 * h
            ma = added_full
        if u > u_ref:
            c *= 1.0 + lam * log(u * inv_u_ref)
        return (weight - a - b * u * u - c) / (m + ma)

    return acceleration


def _with_fins(fins, tab: ScalarTables, tot0: float, tot1: float) -> tuple[float, float]:
    """
    Return C(h0) and dC/dh beyond the switch with the fins' force folded in (C12).

    There the fins lie wholly in the last, linear piece of s_u: their force is affine in d.
    """
    f_at = fins(tab.switch)
    f_slope = fins(tab.switch + 1.0) - f_at
    return (tot0 + f_at - f_slope * (tab.switch - tab.half_radius - tab.beyond[-1]),
            tot1 + f_slope)
