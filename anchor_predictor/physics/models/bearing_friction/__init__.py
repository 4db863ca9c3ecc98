# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The classical tip-bearing and shaft-friction model (docs/model.md C15, C16; ours).

The fast path is ``resistance.BearingFrictionResistance`` (closed forms per profile
piece), the plain reference ``reference.DirectBearingFriction`` (quadrature at every
right-hand side) and the band's tables ``tables.BearingFrictionTables`` (unit terms
weighted per sample). Units: m, s, kg, N.
"""

from __future__ import annotations

from anchor_predictor.physics.integrate.contract import SoilModel
from anchor_predictor.physics.models.bearing_friction.reference import DirectBearingFriction
from anchor_predictor.physics.models.bearing_friction.resistance import BearingFrictionResistance
from anchor_predictor.physics.models.bearing_friction.tables import ensemble_soil

MODEL = SoilModel("bearing_friction", BearingFrictionResistance, DirectBearingFriction,
                  ensemble_soil)
