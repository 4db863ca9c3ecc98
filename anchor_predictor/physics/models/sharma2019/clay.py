# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Rate-dependent clay on the anchor: Sharma (2019) equations (2.9)-(2.14), (2.17), (2.18).

Conventions (docs/model.md): z is the position along the anchor in the source frame (m), h the
position of the mudline in that frame (m), so a point at z lies at depth d = h - z below
the mudline. u > 0 is the downward speed (m/s). Stresses and pressures are in Pa, tension
positive. The strength is generalised to K = R_f (s_u0 + k d) (docs/model.md C9) and, for
site profiles, to K = R_f s_u(d) with a local density and a lithostatic far field
(docs/model.md C11; the ``profile_*`` functions, of which the linear ones are a case).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from anchor_predictor.physics.arrays import FloatArray

SQRT3 = math.sqrt(3.0)


def shear_strength(depth_m: ArrayLike, factor: float, strength_gradient_pa_m: float,
                   mudline_strength_pa: float = 0.0) -> FloatArray:
    """Maximum shear strength K = R_f (s_u0 + k d) (Pa): (2.10) with docs/model.md C9."""
    return factor * (mudline_strength_pa + strength_gradient_pa_m * np.asarray(depth_m, float))


def stress_components(r_m: ArrayLike, z_m: ArrayLike, pressure_pa: ArrayLike,
                      strength_pa: ArrayLike
                      ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """
    (sigma_rr, sigma_zz, sigma_rz, sigma_thth) in Pa of the post-yield stress (2.12).

    sigma = -p 1 + (K / sqrt 3) {(cos^2 - 2 sin^2) e_r e_r + e_th e_th
            + (sin^2 - 2 cos^2) k k - 3 sin cos (e_r k + k e_r)}, phi the polar angle.
    """
    r, z = np.asarray(r_m, float), np.asarray(z_m, float)
    rt = np.hypot(r, z)
    s, c = r / rt, z / rt
    kk = np.asarray(strength_pa, float) / SQRT3
    p = np.asarray(pressure_pa, float)
    return (-p + kk * (c * c - 2.0 * s * s),
            -p + kk * (s * s - 2.0 * c * c),
            -3.0 * kk * s * c,
            -p + kk)


def radial_pressure_gradient(r_m: ArrayLike, z_m: ArrayLike, h_m: float, speed_m_s: float,
                             dudt_m_s2: float,
                             radius_m: float, soil_density_kg_m3: float, factor: float,
                             strength_gradient_pa_m: float, mudline_strength_pa: float = 0.0
                             ) -> FloatArray:
    """
    dp/dr (Pa/m) of equation (2.17), with K = R_f (s_u0 + k (h - z)), dK/dz = -R_f k.

    dp/dr = -rho_s R^2 r / (4 r~^3) {du/dt - 3 z u^2 / r~^2 - R^2 u^2 / (2 r~^3)}
            - sqrt(3) r / r~^2 (2 K + z dK/dz).
    """
    r, z = np.asarray(r_m, float), np.asarray(z_m, float)
    rt = np.hypot(r, z)
    u2 = speed_m_s ** 2
    inertia = -soil_density_kg_m3 * radius_m ** 2 * r / (4.0 * rt ** 3) * (
        dudt_m_s2 - 3.0 * z * u2 / rt ** 2 - radius_m ** 2 * u2 / (2.0 * rt ** 3))
    strength = factor * (mudline_strength_pa + strength_gradient_pa_m * (h_m - z))
    two_k_plus_z_dk = 2.0 * strength - z * factor * strength_gradient_pa_m
    gradient: FloatArray = inertia - SQRT3 * r / rt ** 2 * two_k_plus_z_dk
    return gradient


def pressure_bracket_terms(z_m: ArrayLike, radius_m: float, plastic_radius_m: float,
                           body_radius_m: ArrayLike
                           ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """
    Return the z-functions of (2.18) for the surface r = F(z), each [f]_{r=F}^{r=r_p}.

    Returns (added, inertia, log) such that (2.18) reads
    p_a = rho_s g (h - z) + rho_s (du/dt) added + rho_s u^2 inertia
          + sqrt(3) R_f (2 s_u0 + k (2h - 3z)) log, with
    added   = R^2/4 (1/r~_F - 1/r~_p)          (m)
    inertia = [z R^2/(4 r~^3) + R^4/(32 r~^4)]  (dimensionless)
    log     = ln(r~_p / r~_F)                  (dimensionless).
    """
    z = np.asarray(z_m, float)
    rt_f2 = np.asarray(body_radius_m, float) ** 2 + z * z
    rt_p2 = plastic_radius_m ** 2 + z * z
    rt_f, rt_p = np.sqrt(rt_f2), np.sqrt(rt_p2)
    added = radius_m ** 2 / 4.0 * (1.0 / rt_f - 1.0 / rt_p)
    inertia = (z * radius_m ** 2 / 4.0 * (1.0 / (rt_p2 * rt_p) - 1.0 / (rt_f2 * rt_f))
               + radius_m ** 4 / 32.0 * (1.0 / rt_p2 ** 2 - 1.0 / rt_f2 ** 2))
    log = 0.5 * np.log(rt_p2 / rt_f2)
    return added, inertia, log


def surface_pressure(z_m: ArrayLike, h_m: float, speed_m_s: float, dudt_m_s2: float,
                     radius_m: float,
                     body_radius_m: ArrayLike, plastic_radius_m: float,
                     soil_density_kg_m3: float,
                     factor: float, strength_gradient_pa_m: float,
                     mudline_strength_pa: float = 0.0, gravity_m_s2: float = 9.81
                     ) -> FloatArray:
    """
    Pressure p_a (Pa) on the anchor's surface r = F(z), equation (2.18) with docs/model.md C9.

    p_a = rho_s g (h - z) + [-rho_s R^2 u'/(4 r~) + rho_s (z R^2/(4 r~^3) + R^4/(32 r~^4)) u^2
          + sqrt(3) R_f (2 s_u0 + k (2h - 3z)) ln r~]_{r=F}^{r=r_p}
    with a lithostatic far field at r_p: the linear case of ``profile_surface_pressure``.
    """
    z = np.asarray(z_m, float)
    return profile_surface_pressure(
        z, soil_density_kg_m3 * gravity_m_s2 * (h_m - z), speed_m_s, dudt_m_s2, radius_m,
        body_radius_m, plastic_radius_m, soil_density_kg_m3, factor,
        mudline_strength_pa + strength_gradient_pa_m * (h_m - z), strength_gradient_pa_m)


def profile_surface_pressure(z_m: ArrayLike, far_field_pa: ArrayLike, speed_m_s: float,
                             dudt_m_s2: float, radius_m: float, body_radius_m: ArrayLike,
                             plastic_radius_m: float, density_kg_m3: ArrayLike, factor: float,
                             strength_pa: ArrayLike, strength_slope_pa_m: ArrayLike
                             ) -> FloatArray:
    """
    Pressure p_a (Pa) on r = F(z) for a strength profile, (2.18) with docs/model.md C11.

    At the point z, at depth d = h - z, with s = s_u(d) (Pa), s' = ds_u/dd (Pa/m), the
    local density rho = rho(d) and the lithostatic far field sigma_v = g int_0^d rho:
    p_a = sigma_v + [-rho R^2 u'/(4 r~) + rho (z R^2/(4 r~^3) + R^4/(32 r~^4)) u^2
          + sqrt(3) R_f (2 s - z s') ln r~]_{r=F}^{r=r_p}
    ((2.17) integrated along r at fixed z with K = R_f s_u(h - z), dK/dz = -R_f s').
    """
    z = np.asarray(z_m, float)
    rho = np.asarray(density_kg_m3, float)
    added, inertia, log = pressure_bracket_terms(z, radius_m, plastic_radius_m, body_radius_m)
    pressure: FloatArray = (
        np.asarray(far_field_pa, float)
        + rho * dudt_m_s2 * added
        + rho * speed_m_s ** 2 * inertia
        + SQRT3 * factor * (2.0 * np.asarray(strength_pa, float)
                            - z * np.asarray(strength_slope_pa_m, float)) * log)
    return pressure


def traction_weights(z_m: ArrayLike, body_radius_m: ArrayLike, slope: ArrayLike
                     ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """
    z-functions of the vertical traction (2.14) per unit pressure and per unit strength.

    (2.14): T = F'(2 s_rz F' - s_rr - s_zz F'^2) / (1 + F'^2)^(3/2) + alpha K / sqrt(1 + F'^2).
    With (2.12) this is T = p g_p + K g_n + alpha K g_s, where
      g_p = F' / sqrt(1 + F'^2)                                   (pressure),
      g_n = F'(-2 sqrt3 sin cos F' - A_rr/sqrt3 - A_zz F'^2/sqrt3) / (1 + F'^2)^(3/2)
            with A_rr = cos^2 - 2 sin^2, A_zz = sin^2 - 2 cos^2   (deviatoric normal),
      g_s = 1 / sqrt(1 + F'^2)                                    (friction, (2.13)),
    all dimensionless; sin = F/r~, cos = z/r~ on the surface.
    """
    z, f, fp = (np.asarray(a, float) for a in (z_m, body_radius_m, slope))
    rt = np.hypot(f, z)
    s, c = f / rt, z / rt
    a_rr, a_zz = c * c - 2.0 * s * s, s * s - 2.0 * c * c
    norm2 = 1.0 + fp * fp
    g_p = fp / np.sqrt(norm2)
    g_n = fp * (-2.0 * SQRT3 * s * c * fp - a_rr / SQRT3 - a_zz * fp * fp / SQRT3) / norm2 ** 1.5
    g_s = 1.0 / np.sqrt(norm2)
    return g_p, g_n, g_s


def vertical_traction(z_m: ArrayLike, h_m: float, speed_m_s: float, dudt_m_s2: float,
                      radius_m: float,
                      body_radius_m: ArrayLike, slope: ArrayLike, plastic_radius_m: float,
                      soil_density_kg_m3: float, factor: float, strength_gradient_pa_m: float,
                      adhesion_factor: float, mudline_strength_pa: float = 0.0,
                      gravity_m_s2: float = 9.81) -> tuple[FloatArray, FloatArray]:
    """
    Compute the vertical traction T (Pa) on the surface, equation (2.14).

    Upward, at z; with (2.12)-(2.13) and the pressure (2.18). Returns (normal part, shear
    part).
    """
    z = np.asarray(z_m, float)
    return profile_vertical_traction(
        z, soil_density_kg_m3 * gravity_m_s2 * (h_m - z), speed_m_s, dudt_m_s2, radius_m,
        body_radius_m, slope, plastic_radius_m, soil_density_kg_m3, factor,
        mudline_strength_pa + strength_gradient_pa_m * (h_m - z), strength_gradient_pa_m,
        adhesion_factor)


def profile_vertical_traction(z_m: ArrayLike, far_field_pa: ArrayLike, speed_m_s: float,
                              dudt_m_s2: float, radius_m: float, body_radius_m: ArrayLike,
                              slope: ArrayLike, plastic_radius_m: float,
                              density_kg_m3: ArrayLike, factor: float, strength_pa: ArrayLike,
                              strength_slope_pa_m: ArrayLike, adhesion_factor: float
                              ) -> tuple[FloatArray, FloatArray]:
    """
    Compute the vertical traction (2.14) for a strength profile.

    Returns the (normal, shear) parts of T (Pa); docs/model.md C11: K = R_f s_u(d) at the
    point's depth. Arguments as ``profile_surface_pressure``.
    """
    z = np.asarray(z_m, float)
    p = profile_surface_pressure(z, far_field_pa, speed_m_s, dudt_m_s2, radius_m,
                                 body_radius_m, plastic_radius_m, density_kg_m3, factor,
                                 strength_pa, strength_slope_pa_m)
    k = factor * np.asarray(strength_pa, float)
    g_p, g_n, g_s = traction_weights(z, body_radius_m, slope)
    return p * g_p + k * g_n, adhesion_factor * k * g_s
