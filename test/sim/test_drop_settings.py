# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The simulated drop's settings object (sim/drop.py ``DropSettings``).

The steps of ``simulate_drop`` and ``write_figure3`` were checked bit-identical against
the code before the split (same PNG bytes, same readings for the same seed); these tests
hold what the split added (the replay figure's: test/plots/test_replay.py).
"""

import numpy as np
import pytest

from anchor_predictor.sim.drop import DropSettings, simulate_drop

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
