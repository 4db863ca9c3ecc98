# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
A deliberately straightforward reference solver for the soil phase of the model.

Same model as :mod:`anchor_predictor.physics.prediction` (Sharma 2019 read as docs/model.md),
computed the slow, obvious way so that the fast path (tabulated integrals in ``resistance.py``,
a hand-written DOPRI5 in ``motion.py``) can be checked against it:

* the right-hand side recomputes, at every evaluation, the surface integral (2.15) of the
  vertical traction (normal and shear parts) and the added mass by adaptive quadrature
  (``gauss_kronrod.py``: QUADPACK's 21-point Gauss-Kronrod rule, global bisection until
  the error estimate |K21 - G10| of EACH integral is below 1e-10 of its value), from the
  per-point physics functions ``clay.profile_vertical_traction``,
  ``clay.pressure_bracket_terms`` and ``shape.ovoid_radius`` / ``shape.ovoid_slope``
  evaluated on all the rule's nodes at once; none of ``resistance.py`` is used;
* the motion (m + M_a) du/dt = m g - N_0 (docs/model.md, "Force and motion") is integrated by
  ``scipy.integrate.solve_ivp`` (RK45, rtol = atol = 1e-8) with a terminal event at u = 0
  (docs/model.md C8).

Choices, all as docs/model.md fixes them: the prediction starts with the tip at the mudline
(d = 0, h = -R/2; item 3); soil acts on the embedded part z_s..min(L, h) with
h = d - R/2 (item 4); the surface element is the paper's T F dz or the area-weighted
T F sqrt(1 + F'^2) dz (item 5, ``model.traction_integral``); K = R_f (s_u0 + k d) (item 9),
or for a site profile K = R_f s_u(d) with the local density and a lithostatic far field
(item 11), the quadrature split where the body crosses a profile point; K includes
``soil.strength_scale``; the rate law of ``soil.rate_law`` (C13); fins (C12) by their own
quadrature of s_u over their embedded length (none of ``fins.py`` is used).

It takes about a tenth of a second per prediction where ``predict`` takes about a
millisecond; use it for tests and the benchmark, not in the node. Units: m, s, kg, N
throughout; d is the tip's depth below the mudline (positive down), u the downward speed.
"""

from __future__ import annotations

import bisect
import math
import warnings
from dataclasses import dataclass

import numpy as np
from scipy.integrate import quad, solve_ivp

from . import clay, shape
from .gauss_kronrod import QuadratureShortfall, gauss_kronrod
from .parameters import Parameters
from .profile import SoilProfile

TWO_PI = 2.0 * math.pi
# Quadrature tolerances: far below the 1e-8 of the time integration, so that the integrals
# are not what limits the agreement with the fast path.
QUAD_EPSREL = 1e-10
QUAD_EPSABS = 0.0
QUAD_LIMIT = 200
# Starting panels per piece of the body: with 8, the first estimate of (2.15) usually meets
# the tolerance, so that most right-hand sides cost one vectorised evaluation.
BODY_PANELS = 8
RTOL = 1e-8
ATOL = 1e-8


@dataclass(frozen=True)
class DirectResult:
    """Outcome of :func:`solve` (SI units; time from the instant of impact)."""

    impact_speed: float   # m/s at the mudline
    final_depth: float    # m, tip depth at rest
    time_to_rest: float   # s
    max_speed: float      # m/s, largest speed on the dense output (2001 instants)
    time: np.ndarray      # s, solver steps and the rest instant
    depth: np.ndarray     # m, tip depth at those instants
    speed: np.ndarray     # m/s
    rhs_evaluations: int  # right-hand-side calls, each costing one adaptive quadrature
    # Largest relative error estimate of an integral that stopped short of QUAD_EPSREL
    # (rounding at tip depths of ~1e-8 m, see gauss_kronrod); 0 when all met it.
    quadrature_shortfall: float = 0.0


class DirectModel:
    """Soil force and equation of motion of one parameter set, by per-point quadrature."""

    def __init__(self, params: Parameters):
        self.params = params
        self.radius = params.anchor_radius
        self.plastic_radius = params.soil_plastic_radius_ratio * params.anchor_radius
        self.area_weighted = params.model_traction_integral == "area_weighted"
        self.z_tip = shape.tip_position(self.radius)
        self.z_tail = shape.tail_position(self.radius, params.anchor_length)
        # The soil at a depth, piece by piece (docs/model.md C11; the linear profile is
        # its one-piece case): the points' depths and, per piece, (S_k, G_k, P_k, Q_k, W_k).
        prof = SoilProfile.from_parameters(params)
        self._depth = np.array(prof.depth, float)
        self._pieces = np.stack((prof.strength, prof.strength_slope, prof.density,
                                 prof.density_slope, prof.overburden)).astype(float)
        self._depth_list, self._piece_list = self._depth.tolist(), self._pieces.T.tolist()
        self._kinks = prof.kinks.tolist()

    @property
    def kinks(self) -> list:
        """Depths (m) of the profile points below the mudline, where s_u' and rho' jump."""
        return list(self._kinks)

    def soil_at(self, depth_m: np.ndarray) -> tuple[np.ndarray, ...]:
        """
        (s_u in Pa, ds_u/dd in Pa/m, rho in kg/m^3, sigma_v in Pa) at depths d >= 0 (m).

        Piece k holds D_k <= d < D_{k+1} (the first piece also what lies above D_0).
        """
        d = np.asarray(depth_m, float)
        k = np.maximum(np.searchsorted(self._depth, d, side="right") - 1, 0)
        strength, slope, rho, rho_slope, overburden = self._pieces[:, k]
        e = d - self._depth[k]
        return (strength + slope * e, slope, rho + rho_slope * e,
                self.params.gravity * (overburden + rho * e + 0.5 * rho_slope * e * e))

    def soil(self, depth_m: float) -> tuple[float, float, float, float]:
        """
        (s_u in Pa, ds_u/dd in Pa/m, rho in kg/m^3, sigma_v in Pa) at depth d >= 0 (m).

        ``soil_at``'s piece rule for one depth in plain floats (the scalar quadratures of
        the fins and of ``bearing_friction_reference`` call it point by point).
        """
        k = max(bisect.bisect_right(self._depth_list, depth_m) - 1, 0)
        strength, slope, rho, rho_slope, overburden = self._piece_list[k]
        e = depth_m - self._depth_list[k]
        return (strength + slope * e, slope, rho + rho_slope * e,
                self.params.gravity * (overburden + rho * e + 0.5 * rho_slope * e * e))

    def _embedded_s_max(self, tip_depth_m: float) -> float:
        """
        Upper limit of the substituted variable s for the embedded range z_s..min(L, h).

        With z = z_s + s^2 and h = d - R/2 = z_s + d, min(L, h) - z_s = min(length, d).
        """
        return math.sqrt(max(min(self.z_tail, tip_depth_m + self.z_tip) - self.z_tip, 0.0))

    def _body_integrand(self, s: np.ndarray, h: float, u: float, rate_factor: float):
        """
        Return the (normal, shear, added-mass) integrands per unit s at nodes s, (n, 3).

        z = z_s + s^2, dz = 2 s ds: F ~ s and F' ~ 1/s at the tip, so the integrands are
        bounded and smooth in s where they are not in z. Normal and shear: the vertical
        traction (2.14) at du/dt = 0 times 2 pi F w dz/ds (N per unit s). Added mass:
        rho(d) R^2/4 (1/r~_F - 1/r~_p) F'/sqrt(1 + F'^2) times the same measure (kg per
        unit s), the du/dt part of the pressure (2.18) projected on the vertical, with the
        local density (C11).
        """
        p = self.params
        z = self.z_tip + s * s
        f = shape.ovoid_radius(z, self.radius)
        strength, slope, rho, far_field = self.soil_at(h - z)
        # Where z rounds to the tip, F = 0 and F' = inf make 0 * inf, masked below.
        with np.errstate(divide="ignore", invalid="ignore"):
            fp = shape.ovoid_slope(z, self.radius)
            norm = np.sqrt(1.0 + fp * fp)
            measure = TWO_PI * f * (norm if self.area_weighted else 1.0) * 2.0 * s
            normal, shear = clay.profile_vertical_traction(
                z, far_field, u, 0.0, self.radius, f, fp, self.plastic_radius, rho,
                rate_factor, strength, slope, p.soil_adhesion_factor)
            added, _, _ = clay.pressure_bracket_terms(z, self.radius, self.plastic_radius, f)
            values = np.stack((normal, shear, rho * added * fp / norm), axis=-1)
            values *= measure[:, None]
        # The integrands' limit at the tip: the measure vanishes like s^2, the traction
        # stays bounded.
        return np.where((f > 0.0)[:, None], values, 0.0)

    def _body(self, tip_depth_m: float, speed_m_s: float, rate_factor: float) -> np.ndarray:
        """
        Return (N_0n, shear, M_a) of the embedded body at (d, u) by one quadrature.

        Over 0..s_max, split where the body crosses a profile point (z = h - D_k: the
        strength gradient and the density gradient jump there).
        """
        s_max = self._embedded_s_max(tip_depth_m)
        if s_max <= 0.0:
            return np.zeros(3)
        h = tip_depth_m + self.z_tip
        cuts = sorted(math.sqrt(h - depth - self.z_tip) for depth in self._kinks
                      if 0.0 < h - depth - self.z_tip < s_max * s_max)
        return gauss_kronrod(lambda s: self._body_integrand(s, h, speed_m_s, rate_factor),
                             [0.0] + cuts + [s_max], rtol=QUAD_EPSREL, limit=QUAD_LIMIT,
                             panels=BODY_PANELS)

    def rate_factor(self, speed_m_s: float) -> float:
        """R_f (2.11) at downward speed u (m/s)."""
        p = self.params
        return float(clay.rate_factor(speed_m_s, self.radius, p.soil_rate_parameter,
                                      p.soil_reference_strain_rate, p.soil_rate_law))

    def fin_forces(self, tip_depth_m: float) -> tuple[float, float]:
        """
        Return the fins' (bearing, shear) at R_f = 1 (N) at tip depth d (m), docs/model.md C12.

        Shear n 2 w alpha * integral of s_u over the fins' embedded length (adaptive
        quadrature, split at the profile points), bearing n N_c w t s_u at the leading
        edge; nothing while the edge is above the mudline.
        """
        p = self.params
        edge = tip_depth_m - p.anchor_fin_offset
        if p.anchor_fin_count == 0 or edge <= 0.0:
            return 0.0, 0.0
        n, w = p.anchor_fin_count, p.anchor_fin_span
        top = max(0.0, edge - p.anchor_fin_length)
        edges = [top] + [k for k in self._kinks if top < k < edge] + [edge]
        # s_u is linear on each piece: scalar quad is cheaper here than the vector rule.
        integral = sum(quad(lambda x: self.soil(x)[0], lo, hi, epsabs=QUAD_EPSABS,
                            epsrel=QUAD_EPSREL, limit=QUAD_LIMIT)[0]
                       for lo, hi in zip(edges[:-1], edges[1:]))
        bearing = n * p.anchor_fin_bearing_factor * w * p.anchor_fin_thickness
        return (bearing * self.soil(edge)[0],
                n * 2.0 * w * p.soil_adhesion_factor * integral)

    def added_mass(self, tip_depth_m: float) -> float:
        """M_a (kg) of the embedded part at tip depth d (m)."""
        return float(self._body(tip_depth_m, 0.0, 1.0)[2])

    def static_forces(self, tip_depth_m: float, speed_m_s: float) -> tuple[float, float]:
        """Upward soil force at du/dt = 0 at (d, u): (normal part N_0n, shear part) in N."""
        rf = self.rate_factor(speed_m_s)
        normal, shear, _ = self._body(tip_depth_m, speed_m_s, rf)
        fin_bearing, fin_shear = self.fin_forces(tip_depth_m)
        return float(normal) + rf * fin_bearing, float(shear) + rf * fin_shear

    def forces(self, tip_depth_m: float, speed_m_s: float) -> tuple[float, float, float]:
        """
        Return the acceleration and the resistance forces at (d, u).

        (du/dt in m/s^2, normal force N, shear force N) at (d, u), as
        ``PenetrationResistance.forces``: the normal force includes the added-mass
        reaction M_a du/dt.
        """
        rf = self.rate_factor(speed_m_s)
        normal, shear, m_a = (float(v) for v in self._body(tip_depth_m, speed_m_s, rf))
        fin_bearing, fin_shear = self.fin_forces(tip_depth_m)
        normal0, shear = normal + rf * fin_bearing, shear + rf * fin_shear
        p = self.params
        accel = (p.anchor_mass * p.gravity - normal0 - shear) / (p.anchor_mass + m_a)
        return accel, normal0 + m_a * accel, shear

    def acceleration(self, tip_depth_m: float, speed_m_s: float) -> float:
        """du/dt (m/s^2) from (m + M_a) du/dt = m g - N_0; one body quadrature per call."""
        return self.forces(tip_depth_m, speed_m_s)[0]


def solve(params: Parameters, impact_speed: float, max_time_s: float = 3600.0
          ) -> DirectResult:
    """
    Integrate the soil phase from the mudline to rest.

    Integrate from the tip at the mudline moving down at ``impact_speed`` (m/s >= 0)
    until the anchor rests. Raises RuntimeError if it has not come to rest by
    ``max_time_s`` (s).
    """
    if not (math.isfinite(impact_speed) and impact_speed >= 0.0):
        raise ValueError(f"impact_speed = {impact_speed!r} m/s: must be a finite number >= 0")
    # Imported here: the models' registry imports this module (the paper's DirectModel).
    from .models import soil_model
    model = soil_model(params).reference(params)
    calls = 0

    def rhs(_t, y):
        nonlocal calls
        calls += 1
        return [y[1], model.acceleration(y[0], y[1])]

    def at_rest(_t, y):
        return y[1]

    at_rest.terminal = True
    # Falling through zero only: at U0 = 0 the start itself is not the rest.
    at_rest.direction = -1

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sol = solve_ivp(rhs, (0.0, max_time_s), [0.0, float(impact_speed)], method="RK45",
                        rtol=RTOL, atol=ATOL, events=at_rest, dense_output=True)
    shortfall = _collect_shortfalls(caught)
    if sol.status != 1 or len(sol.t_events[0]) == 0:
        raise RuntimeError(f"no rest within {max_time_s:g} s ({sol.message})")
    t_rest = float(sol.t_events[0][0])
    d_rest = float(sol.y_events[0][0][0])
    # The solver's last step ends at the event instant; replace it by the exact rest state.
    time = np.append(sol.t[:-1], t_rest) if sol.t[-1] == t_rest else np.append(sol.t, t_rest)
    depth = np.append(sol.y[0][:len(time) - 1], d_rest)
    speed = np.append(sol.y[1][:len(time) - 1], 0.0)
    # The peak usually falls inside a step; the dense output costs no quadrature.
    max_speed = max(float(np.max(sol.sol(np.linspace(0.0, t_rest, 2001))[1])),
                    float(np.max(speed)))
    return DirectResult(float(impact_speed), d_rest, t_rest, max_speed, time, depth, speed,
                        calls, shortfall)


def _collect_shortfalls(caught) -> float:
    """
    Return the worst QuadratureShortfall of a solve's warnings; re-issue the others.

    A shortfall below the time integration's RTOL cannot move the result at its
    tolerance, so it is only returned; a larger one warns once for the solve.
    """
    worst = 0.0
    for w in caught:
        if isinstance(w.message, QuadratureShortfall):
            worst = max(worst, w.message.relative_error)
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    if worst > RTOL:
        warnings.warn(QuadratureShortfall(
            f"solve: an integral stopped at {worst:.2g} relative error, above the "
            f"time integration's rtol = {RTOL:g}", worst), stacklevel=3)
    return worst
