# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Implausible settings refused by the schema (issue 9 defect 10).

A seabed lighter than the sea water, an empty frame id.
"""

import pytest

from anchor_predictor.physics.schema.specs import ParameterError
from anchor_predictor.tracking import InputRejected, Settings, Tracker


@pytest.mark.parametrize("density", [1.0, 500.0, 1025.0])
def test_soil_lighter_than_water_is_refused_with_the_reason(params, density):
    with pytest.raises(ParameterError, match=r"^soil.density = .*: must exceed "
                                             r"water.density = 1025 kg/m\^3 \(a seabed "
                                             r"clay .* denser than the sea water"):
        params.updated({"soil.density": density})
    tracker = Tracker(params)
    # As a parameter change and as a soil message alike (kind named).
    with pytest.raises(InputRejected, match="must exceed water.density") as exc:
        tracker.check_parameters({"soil.density": density})
    assert exc.value.kind == "parameter"
    outcome = tracker.soil(f"soil.density: {density}")
    assert not outcome.accepted and "denser than the sea water" in outcome.reason
    assert tracker.params == params


def test_the_rule_is_across_the_two_densities(params):
    """Fresh water (1000) under a 1010 kg/m^3 mud is fine; heavier brine over it is not."""
    fresh = params.updated({"water.density": 1000.0, "soil.density": 1010.0})
    assert fresh.soil_density == 1010.0
    with pytest.raises(ParameterError, match="must exceed water.density = 1020"):
        fresh.updated({"water.density": 1020.0})


@pytest.mark.parametrize("frame", ["", "   "])
def test_empty_frame_id_is_refused(params, frame):
    with pytest.raises(ParameterError, match=r"^node.frame_id = .*: must not be empty"):
        Settings().updated({"node.frame_id": frame})
    with pytest.raises(InputRejected, match="must not be empty"):
        Tracker(params).check_parameters({"node.frame_id": frame})
    assert Settings().updated({"node.frame_id": "seabed"}).frame_id == "seabed"
