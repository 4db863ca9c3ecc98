# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The simulated drop's settings object and the replay figure of a recording cut at impact.

The steps of ``simulate_drop``, ``write_figure3`` and ``write_plot`` were checked
bit-identical against the code before the split (same PNG bytes, same readings for the
same seed); these tests hold what the split added.
"""

import dataclasses

import numpy as np
import pytest

from anchor_predictor import bags
from anchor_predictor.replay import offline
from anchor_predictor.replay.soil_series import soil_series
from anchor_predictor.sim.drop import DropSettings, simulate_drop
from anchor_predictor.tracking import load_config

ARRAYS = ("height_stamps_ns", "heights", "speed_stamps_ns", "vertical_velocities",
          "true_heights", "true_vertical_velocities", "true_depths_at_speed")


def test_settings_object_and_keywords_give_the_same_drop(params):
    settings = DropSettings(seed=5, imu_rate=40.0, after_impact="zero")
    by_object = simulate_drop(params, 15.0, settings)
    by_keywords = simulate_drop(params, 15.0, seed=5, imu_rate=40.0, after_impact="zero")
    changed = simulate_drop(params, 15.0, settings, seed=6)
    for name in ARRAYS:
        assert np.array_equal(getattr(by_object, name), getattr(by_keywords, name)), name
    assert not np.array_equal(changed.heights, by_object.heights)
    assert np.array_equal(changed.true_heights, by_object.true_heights)
    assert settings.seed == 5   # the object given is left as it was


def test_an_unknown_setting_is_refused(params):
    with pytest.raises(TypeError, match="imu_rat"):
        simulate_drop(params, 15.0, imu_rat=40.0)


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
