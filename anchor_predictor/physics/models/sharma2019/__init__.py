# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The paper's model, Sharma (2019) (2.1)-(2.18) as docs/model.md reads it (C1-C14).

The fast path is ``resistance.PenetrationResistance`` (tabulated (2.15), "Evaluating it
fast", evaluated on floats by ``scalar_rhs``), the reference ``reference.DirectModel``
(quadrature of (2.15) at every right-hand side) and the band's tables
``tables.SoilTables``: the density tables of the nominal anchor and strength tables of
unit soil coefficients, weighted per sample (docs/uncertainty.md). The clay (2.9)-(2.18)
is ``clay``, the flow around the ovoid (2.2)-(2.7) ``flow``, a site profile's piecewise
integration ``layered``. Units: m, s, kg, N.
"""

from __future__ import annotations

from anchor_predictor.physics.integrate.contract import SoilModel
from anchor_predictor.physics.models.sharma2019.reference import DirectModel
from anchor_predictor.physics.models.sharma2019.resistance import PenetrationResistance
from anchor_predictor.physics.models.sharma2019.tables import ensemble_soil

MODEL = SoilModel("sharma2019", PenetrationResistance, DirectModel, ensemble_soil)
