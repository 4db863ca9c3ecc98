# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Site soil profiles: piecewise-linear strength and density with depth (docs/model.md C11).

A profile is a list of points at depths D_0 = 0 < D_1 < ... < D_{n-1} (m below the
mudline) with strengths S_k (Pa) and densities P_k (kg/m^3). On piece k, the depth range
[D_k, D_{k+1}) (the last piece is [D_{n-1}, inf)),

    s_u(d) = S_k + G_k (d - D_k),     rho(d) = P_k + Q_k (d - D_k),

with G_k, Q_k the gradients to the next point; the last piece keeps the last segment's
strength gradient if it does not fall (0 for a single point, or when the last segment
falls: the strength is then held at S_{n-1}, docs/model.md C14) and a constant density
(Q = 0). The linear
profile of ``soil.mudline_strength`` and ``soil.strength_gradient`` is the one-point
profile (S_0 = s_u0, G_0 = k, P_0 = rho_s). ``soil.strength_scale`` multiplies every S_k
and G_k (K = R_f scale s_u).

The far field is lithostatic, sigma_v(d) = g * integral_0^d rho (Pa); on piece k,
sigma_v = g (W_k + P_k e + Q_k e^2 / 2) with e = d - D_k and W_k = integral_0^{D_k} rho
(kg/m^2).

The paper's model integrates (2.15) over such a profile piece by piece
(``models.sharma2019.layered``); the bearing-friction model in closed form per piece.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from anchor_predictor.physics.arrays import FloatArray, IntArray

from anchor_predictor.physics.schema.parameters import Parameters
from anchor_predictor.physics.schema.rules import has_profile


@dataclass(frozen=True)
class SoilProfile:
    """A piecewise-linear strength and density profile (SI units; see the module doc)."""

    depth: FloatArray           # D_k (m)
    strength: FloatArray        # S_k (Pa), strength_scale included
    strength_slope: FloatArray  # G_k (Pa/m) on piece k
    density: FloatArray         # P_k (kg/m^3)
    density_slope: FloatArray   # Q_k (kg/m^4) on piece k
    overburden: FloatArray      # W_k = integral_0^{D_k} rho (kg/m^2)
    gravity: float              # m/s^2
    tabulated: bool             # from soil.profile_* (True) or the linear parameters

    @classmethod
    def from_parameters(cls, params: Parameters) -> "SoilProfile":
        """Return the profile a parameter set describes (its site profile, else the linear one)."""
        scale = params.soil_strength_scale
        if not has_profile(params):
            one = np.zeros(1)
            return cls(one, np.array([scale * params.soil_mudline_strength]),
                       np.array([scale * params.soil_strength_gradient]),
                       np.array([params.soil_density]), np.zeros(1), one.copy(),
                       params.gravity, False)
        depth = np.asarray(params.soil_profile_depth, float)
        strength = scale * np.asarray(params.soil_profile_strength, float)
        density = (np.asarray(params.soil_profile_density, float)
                   if params.soil_profile_density else np.full(depth.size, params.soil_density))
        gaps = np.diff(depth)
        g_s = np.diff(strength) / gaps
        # Below the last point the strength never decreases (docs/model.md C14).
        g_s = np.append(g_s, max(g_s[-1], 0.0) if g_s.size else 0.0)
        q = np.append(np.diff(density) / gaps, 0.0)
        overburden = np.concatenate(([0.0], np.cumsum(0.5 * (density[:-1] + density[1:])
                                                      * gaps)))
        return cls(depth, strength, g_s, density, q, overburden, params.gravity, True)

    @property
    def last_depth(self) -> float:
        """Depth of the last point (m): below it the profile is extrapolated."""
        return float(self.depth[-1])

    @property
    def tail_held(self) -> bool:
        """
        Return True when the data's last segment falls, so the tail is held (C14).

        Below the last point the strength is then the constant S_{n-1}, not the falling
        line's continuation (docs/model.md C14).
        """
        return self.tabulated and self.depth.size > 1 and bool(
            self.strength[-1] < self.strength[-2])

    @property
    def kinks(self) -> FloatArray:
        """Depths (m) where a gradient may jump: every point but the mudline."""
        return self.depth[1:]

    def piece(self, depth_m: ArrayLike) -> IntArray:
        """Index k of the piece holding each depth d >= 0 (m)."""
        return np.clip(np.searchsorted(self.depth, depth_m, side="right") - 1, 0, None)

    def strength_at(self, depth_m: ArrayLike) -> FloatArray:
        """s_u(d) (Pa, scaled), d >= 0 in m."""
        d = np.asarray(depth_m, float)
        k = self.piece(d)
        return self.strength[k] + self.strength_slope[k] * (d - self.depth[k])

    def strength_slope_at(self, depth_m: ArrayLike) -> FloatArray:
        """ds_u/dd (Pa/m, scaled) at d (the gradient of the piece holding d)."""
        return self.strength_slope[self.piece(np.asarray(depth_m, float))]

    def density_at(self, depth_m: ArrayLike) -> FloatArray:
        """rho(d) (kg/m^3)."""
        d = np.asarray(depth_m, float)
        k = self.piece(d)
        return self.density[k] + self.density_slope[k] * (d - self.depth[k])

    def lithostatic_at(self, depth_m: ArrayLike) -> FloatArray:
        """sigma_v(d) = g * integral_0^d rho (Pa)."""
        d = np.asarray(depth_m, float)
        k = self.piece(d)
        e = d - self.depth[k]
        return self.gravity * (self.overburden[k] + self.density[k] * e
                               + 0.5 * self.density_slope[k] * e * e)


def held_tail_note(params: Parameters) -> str:
    """
    Return, in words, that the strength is held below the profile (empty if it is not).

    For the tools' warnings on a result beyond the profile: non-empty only when a site
    profile's last segment falls, so that below its last point the strength is held at
    the last value (docs/model.md C14). Pa (strength_scale included), m.
    """
    prof = SoilProfile.from_parameters(params)
    if not prof.tail_held:
        return ""
    return (f"below {prof.last_depth:g} m it is held at its last value, "
            f"{prof.strength[-1]:.6g} Pa, as the profile's last segment falls "
            "(docs/model.md C14)")


def not_clay_note(params: Parameters) -> str:
    """
    Return the warning of a profile flagged not clay (empty if it is not).

    ``soil.profile_material = not_clay`` is anchor-profile's flag, carried as data, for CPT
    records with q_t > 10 MPa (issue 31 item 8): every tool shows this text.
    """
    if params.soil_profile_material != "not_clay":
        return ""
    return ("soil.profile_material = not_clay: the site profile comes from data that do not "
            "look like clay (anchor-profile: CPT records with q_t > 10 MPa, a sand's); "
            "s_u = (q_t - sigma_v0) / N_kt and the clay model do not hold there, so the "
            "prediction, made as for clay, is not reliable")


# Issue 31 item 6: a prediction resting where the strength extrapolated below the profile
# exceeds this many times the last data point's is warned about (as a held tail is).
EXTRAPOLATION_FACTOR = 2.0


def steep_tail_note(params: Parameters, depth_m: float) -> str:
    """
    Return, in words, that the strength at ``depth_m`` is extrapolated far beyond the data.

    Non-empty only with a site profile, ``depth_m`` below its last point and the strength
    there, continued at the last segment's gradient, more than EXTRAPOLATION_FACTOR times
    the last point's (before, only a falling tail was said: WFS1-5A's last gradient of
    32 MPa/m went on silently). Pa (strength_scale included), m.
    """
    if not has_profile(params):
        return ""
    prof = SoilProfile.from_parameters(params)
    last = float(prof.strength[-1])
    if depth_m <= prof.last_depth or prof.tail_held:
        return ""
    there = float(prof.strength_at(depth_m))
    if not there > EXTRAPOLATION_FACTOR * last:
        return ""
    slope = float(prof.strength_slope_at(depth_m))
    ratio = f"{there / last:.3g} times" if last > 0.0 else "infinitely many times"
    return (f"at {depth_m:.3f} m the strength continued at the last segment's gradient "
            f"({slope:.6g} Pa/m below {prof.last_depth:g} m) is {there:.6g} Pa, {ratio} "
            f"the last data point's {last:.6g} Pa: more than {EXTRAPOLATION_FACTOR:g} "
            "(docs/model.md C14)")


def extrapolation_note(params: Parameters, depth_m: float) -> str:
    """Return the words for a result at ``depth_m`` beyond the profile: held or steep."""
    return held_tail_note(params) or steep_tail_note(params, depth_m)
