# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The contract between a soil model and the model-blind integrators (docs/model.md C15).

A soil model is the soil phase of a prediction; the water phase (``anchor.water``) is
shared. Each model (a folder of ``models/``) gives, for one parameter set, three
implementations of the same physics, typed here as Protocols so that the integrators
and drivers depend on this module, never on one model:

* :class:`Resistance`, the fast path: du/dt(d, u) on floats for the scalar integrator,
  the events where it stops or restarts, and the force split of
  :class:`ResistanceCoefficients`;
* :class:`ReferenceModel`, the plain second implementation (quadrature at every call)
  that ``integrate.reference.solve`` integrates with scipy;
* :class:`EnsembleTables` with :class:`EnsembleSoil`, the band's shared tables and
  per-row weights, integrated for many rows at once by ``integrate.vector``.

:class:`SoilModel` bundles the three factories under the model's ``model.kind``; the
registry (``models``) maps kinds to them. Units: m, s, kg, N.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Protocol, TypeAlias

from numpy.typing import ArrayLike

from anchor_predictor.physics.arrays import FloatArray
from anchor_predictor.physics.integrate.scalar import Crossing
from anchor_predictor.physics.schema.parameters import Parameters

# A coefficient at tip depths (arrays) or at one depth (a float or numpy float).
FloatOrArray: TypeAlias = "FloatArray | float"
# du/dt (m/s^2) at tip depth d (m) and downward speed u (m/s), on plain floats.
ScalarAcceleration: TypeAlias = Callable[[float, float], float]


@dataclass(frozen=True)
class ResistanceCoefficients:
    """
    A, B, C_n, C_s, M_a of a model's force split, at tip depths (arrays or floats).

    N = A + B u^2 + R_f(u) (C_n + C_s) + M_a du/dt (docs/model.md, "Evaluating it
    fast"); a model without added mass gives M_a = 0.
    """

    lithostatic: FloatOrArray      # A (N)
    inertia: FloatOrArray          # B (N s^2/m^2)
    strength_normal: FloatOrArray  # C_n (N), multiplied by R_f
    friction: FloatOrArray         # C_s (N), multiplied by R_f
    added_mass: FloatOrArray       # M_a (kg)


class Resistance(Protocol):
    """The fast path's soil force of one model for one parameter set."""

    params: Parameters
    reference_speed: float  # m/s: 2 R gamma_dot_ref, where the rate law starts (2.11)

    def scalar_acceleration(self) -> ScalarAcceleration:
        """Return du/dt(d, u) on plain floats for the scalar integrator."""

    def soil_events(self) -> list[Crossing]:
        """Return the rest (u falling through 0, C8) first, then the kinks to restart at."""

    def coefficients(self, tip_depth_m: ArrayLike) -> ResistanceCoefficients:
        """Return the force split at tip depths d >= 0 (m), fins included."""

    def forces(self, tip_depth_m: ArrayLike, speed_m_s: ArrayLike
               ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Return du/dt (m/s^2) and the normal and shear resistance (N) at (d, u)."""

    def rate_factor(self, speed_m_s: ArrayLike) -> FloatArray:
        """Return R_f (2.11) at downward speeds u (m/s)."""

    def beyond_profile(self, tip_depth_m: float) -> bool:
        """Return True when the tip lies below a site profile's last point (C11, C14)."""


class ReferenceModel(Protocol):
    """The plain reference of one model for one parameter set (quadrature per call)."""

    def acceleration(self, tip_depth_m: float, speed_m_s: float) -> float:
        """Return du/dt (m/s^2) at (d, u)."""


class EnsembleTables(Protocol):
    """A model's tables shared by the rows of an ensemble (the band's samples)."""

    events: tuple[Crossing, ...]  # as Resistance.soil_events of the nominal set
    reference_speed: float        # m/s

    def acceleration(self, density_ratio: FloatArray, strength_weights: FloatArray,
                     rate_parameter: FloatArray, d: FloatArray, u: FloatArray,
                     fin_weights: FloatArray | None = None) -> FloatArray:
        """Return du/dt (m/s^2) of rows at (d, u), each with its own weights."""


@dataclass(frozen=True)
class EnsembleSoil:
    """The ensemble's soil phase of one model for many rows (``integrate.vector``)."""

    tables: EnsembleTables
    density_ratio: FloatArray            # rho_i / rho_0
    strength_weights: FloatArray         # (rows, terms): the model's own unit terms
    fin_weights: FloatArray | None       # (rows, 2 J): the fins' unit terms (C12), or None


# A parameter's row values by its dotted name (the band's samples).
RowValues: TypeAlias = Callable[[str], FloatArray]


@dataclass(frozen=True)
class SoilModel:
    """A soil model: its name (``model.kind``) and the factories of its implementations."""

    kind: str
    resistance: Callable[[Parameters], Resistance]
    reference: Callable[[Parameters], ReferenceModel]
    ensemble: Callable[[Parameters, RowValues, int], EnsembleSoil]
