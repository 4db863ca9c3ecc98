# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
What is built on many predictions: the band, its percentiles, and drop planning.

``band`` (P10/P50/P90 over the site's uncertainty, docs/uncertainty.md),
``percentiles`` and ``speed_band`` (its statistics), ``planning`` (the smallest release
height for a target depth, docs/planning.md) on ``quantile`` (the band's quantile of the
final depth at a release height).
"""
