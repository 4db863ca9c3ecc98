# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The replay figure (plots/replay.py) of a recording cut at impact.

The steps of ``write_plot`` were checked bit-identical against the code before the
split (same PNG bytes); this test holds what the split added.
"""

import dataclasses

from anchor_predictor import bags
from anchor_predictor.replay import offline
from anchor_predictor.replay.soil_series import soil_series
from anchor_predictor.sim.drop import simulate_drop
from anchor_predictor.tracking import load_config


def test_a_recording_cut_at_impact_still_gets_its_figure(params, tmp_path):
    """Without speed in the soil there is no panel (d); it used to fail (UnboundLocalError)."""
    drop = simulate_drop(params, 12.0, seed=3, hang_time=1.0, rest_time=0.0)
    before = drop.speed_stamps_ns < drop.impact_ns
    cut = dataclasses.replace(
        drop, speed_stamps_ns=drop.speed_stamps_ns[before],
        vertical_velocities=drop.vertical_velocities[before],
        true_vertical_velocities=drop.true_vertical_velocities[before],
        true_depths_at_speed=drop.true_depths_at_speed[before])
    bags.write_simulated_drop(cut, tmp_path / "cut")
    run = offline.replay(tmp_path / "cut", *load_config(None)[:2])
    assert run.predictions and soil_series(run) is None
    from matplotlib.image import imread
    from anchor_predictor.plots.replay import write_plot
    image = imread(write_plot(tmp_path / "cut.png", run))
    assert image.shape[:2] == (round(8.6 * 130), round(9.0 * 130))   # one column
