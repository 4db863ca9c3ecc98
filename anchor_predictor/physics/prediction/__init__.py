# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
One prediction: a start state checked (``start``) and integrated to rest (``predictor``).

The water phase (``anchor.water``) then the soil phase of the parameter set's model
(``models.soil_model``), on the scalar integrator (``integrate.scalar``).
"""
