# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Bag replay with a site profile on the soil topic (docs/model.md C11).

The recorded soil message carries the three arrays, the replay applies them as the node
would, and every later prediction is the library's for the site profile.
"""

from __future__ import annotations

import yaml

from anchor_predictor import bags, replay
from anchor_predictor.model import load_parameters, predict
from anchor_predictor.sim import drop as drop_simulation

from ..helpers import PARAMS_FILE

PROFILE = {"soil.profile_depth": [0.0, 4.0, 5.0, 15.0, 30.0],
           "soil.profile_strength": [1000.0, 6000.0, 20000.0, 30000.0, 50000.0],
           "soil.profile_density": [1450.0, 1550.0, 1750.0, 1800.0, 1900.0]}


def test_replay_applies_a_recorded_site_profile(tmp_path):
    params = load_parameters(PARAMS_FILE)
    site = params.updated(PROFILE)
    drop = drop_simulation.simulate_drop(site, drop_height=12.0, hang_time=1.0,
                                         rest_time=0.5, soil_time=0.2, imu_offset=0.047,
                                         start_ns=1_700_000_000_000_000_000, seed=3)
    soil = yaml.safe_load(drop.soil_text)
    assert {k: soil[k] for k in PROFILE} == PROFILE  # arrays as YAML lists
    path = tmp_path / "site_bag"
    bags.write_simulated_drop(drop, path)
    # The parameter file has no profile: the bag's soil message brings it.
    run = replay.replay(path, params)
    assert run.soil_updates and not run.rejected
    after = [r for r in run.predictions if r.bag_time_ns >= run.soil_updates[0]]
    assert len(after) > 10
    for record in after:
        assert record.request.params == site
        request = record.request
        expected = (predict(site, tip_depth=request.tip_depth, speed=request.speed)
                    if request.tip_depth is not None else
                    predict(site, drop_height=request.drop_height, speed=request.speed))
        assert record.prediction.final_depth == expected.final_depth
        assert record.prediction.beyond_profile == expected.beyond_profile
    # Not the linear soil's answer: the predictions from above the mudline differ.
    above = [r for r in after if r.request.tip_depth is None]
    assert above and all(
        abs(r.prediction.final_depth - predict(params, drop_height=r.request.drop_height,
                                               speed=r.request.speed).final_depth) > 0.1
        for r in above)
