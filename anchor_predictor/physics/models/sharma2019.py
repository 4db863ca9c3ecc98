# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The paper's model, Sharma (2019) (2.1)-(2.18) as docs/model.md reads it (C1-C14).

The fast path is ``resistance.PenetrationResistance`` (tabulated (2.15), "Evaluating it
fast"), the reference ``reference_solver.DirectModel`` (quadrature of (2.15) at every
right-hand side) and the band's tables ``ensemble.SoilTables``: the density tables of the
nominal anchor and strength tables of unit soil coefficients, weighted per sample
(docs/uncertainty.md). Units: m, s, kg, N.
"""

from __future__ import annotations

import functools

import numpy as np

from .. import ensemble, fins
from ..parameter_rules import has_profile
from ..resistance import PenetrationResistance
from .base import UNIT, EnsembleSoil, SoilModel, fin_terms


def reference(params):
    """Return the plain reference model (``reference_solver.DirectModel``) of a parameter set."""
    # Imported here: reference_solver looks the models up in this package.
    from ..reference_solver import DirectModel
    return DirectModel(params)


def ensemble_soil(p, value, count: int) -> EnsembleSoil:
    """
    Return the band's tables and per-row weights for ``count`` rows (docs/uncertainty.md).

    C = scale (su0 [(1 - alpha) Cn_su + alpha (Cn + Cs)_su] + k [same]_k), each table of a
    unit coefficient; a site profile is one unit profile (scale 1). ``value(name)`` gives
    a parameter's row values.
    """
    nominal, polys, units = _unit_tables(p)
    su0, k = value("soil.mudline_strength"), value("soil.strength_gradient")
    alpha, scale = value("soil.adhesion_factor"), value("soil.strength_scale")
    if has_profile(p):
        w = np.stack([scale * (1 - alpha), scale * alpha], axis=1)
    else:
        w = np.stack([scale * su0 * (1 - alpha), scale * su0 * alpha,
                      scale * k * (1 - alpha), scale * k * alpha], axis=1)
    # Fewest tables: an orthogonal basis of the weights' column space.
    _, sv, vt = np.linalg.svd(w, full_matrices=False)
    rank = max(1, int(np.count_nonzero(sv > 1e-12 * max(sv[0], 1e-300))))
    vt = vt[:rank]
    strength = [ensemble.combine(polys, vt[j]) for j in range(rank)]
    fin_basis, fin_weights = fin_terms(p, units, value, scale, su0, k, alpha)
    # A site density profile is not varied (check_uncertainty refuses soil.density).
    return EnsembleSoil(ensemble.SoilTables(nominal, strength, fin_basis),
                        value("soil.density") / p.soil_density, w @ vt.T, fin_weights)


@functools.lru_cache(maxsize=8)
def _unit_tables(p):
    """
    Return the nominal resistance, the unit strength tables and the fins' unit strengths.

    They depend on the parameter set alone (the rows only weight them): built once per
    set, however many ensembles are made of it (an MCMC's every step, band.final_depths).
    Unit coefficients in ``ensemble_soil``'s weight order: (1 - alpha), alpha for a site
    profile; su0 (1 - alpha), su0 alpha, k (1 - alpha), k alpha for the linear one.
    """
    if has_profile(p):
        bases = [PenetrationResistance(p.updated({**UNIT, "soil.adhesion_factor": a}))
                 for a in (0.0, 1.0)]
    else:
        bases = [PenetrationResistance(p.updated({
            **UNIT, "soil.mudline_strength": s0, "soil.strength_gradient": kk,
            "soil.adhesion_factor": a}))
            for s0, kk in ((1.0, 0.0), (0.0, 1.0)) for a in (0.0, 1.0)]
    return (PenetrationResistance(p), [ensemble.range_polys(res).strength() for res in bases],
            [fins.FinStrength.of(res.profile) for res in bases[::2]])


MODEL = SoilModel("sharma2019", PenetrationResistance, reference, ensemble_soil)
