# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The physics of anchor_predictor: a pure library (no ROS), SI units throughout.

Sub-packages by role, imported one way only (each may use those before it):
``shape`` (the Rankine ovoid, Sharma 2019 (2.8)) -> ``schema`` (parameters) ->
``integrate`` (model-blind numerics and the model contract) -> ``soil`` -> ``anchor`` ->
``models`` (one folder per soil model, and the registry) -> ``prediction`` -> ``studies``
(band, planning). The public facade is :mod:`anchor_predictor.model`.
"""
