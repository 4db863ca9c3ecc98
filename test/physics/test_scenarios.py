# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The bundled scenarios of config/scenarios.

They load, they predict, and Figure 3 reproduces the reference table of docs/model.md.
"""

import numpy as np
import pytest

from anchor_predictor.model import load_parameters, predict
from anchor_predictor.physics.shape import ovoid_volume

from ..helpers import REPO

SCENARIOS = REPO / "config" / "scenarios"
NAMES = ("figure3", "figure3_uncertain", "figure4_tyro86", "figure5_centrifuge",
         "layered_site", "finned_dpa")
SPEEDS = (0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0)

# docs/model.md, "Reference values": U0 -> (final tip depth m, time to rest s, max speed m/s)
# with the paper's surface form, and (final tip depth, time to rest) area-weighted.
PAPER = {0.0: (30.41, 3.716, 13.63), 10.0: (33.56, 2.857, 16.91),
         20.0: (40.71, 2.392, 24.29), 30.0: (49.39, 2.154, 33.16)}
AREA_WEIGHTED = {0.0: (27.42, 3.562), 10.0: (30.48, 2.707),
                 20.0: (37.25, 2.259), 30.0: (45.30, 2.033)}


def load(name):
    return load_parameters(SCENARIOS / f"{name}.yaml")


def test_the_scenarios_are_bundled():
    assert sorted(p.stem for p in SCENARIOS.glob("*.yaml")) == sorted(NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_every_number_carries_a_comment(name):
    """On its own line, or in a comment block directly above it (for the long ones)."""
    lines = (SCENARIOS / f"{name}.yaml").read_text().splitlines()
    for number, line in enumerate(lines, 1):
        code = line.split("#", 1)[0].strip()
        if code.endswith(":") or not code or code.startswith("/**"):
            continue
        above = lines[number - 2].strip() if number > 1 else ""
        assert "#" in line or above.startswith("#"), \
            f"{name}.yaml line {number} has no comment: {line!r}"


@pytest.mark.parametrize("name", NAMES)
def test_scenario_predicts_to_rest(name):
    params = load(name)
    depths, times = [], []
    for u0 in SPEEDS:
        result = predict(params, impact_speed=u0)
        assert np.isfinite(result.final_depth) and result.final_depth > 0.0
        assert result.time_to_rest > 0.0
        assert result.profile.speed[-1] == 0.0
        assert result.max_speed >= u0
        depths.append(result.final_depth)
        times.append(result.time_to_rest)
    # Section 3: faster impacts go deeper and stop earlier.
    assert np.all(np.diff(depths) > 0.0)
    assert np.all(np.diff(times) < 0.0)


@pytest.mark.parametrize("u0", sorted(PAPER))
def test_figure3_paper_form_matches_the_reference_table(u0):
    params = load("figure3")
    assert params.model_traction_integral == "paper"
    depth, time, max_speed = PAPER[u0]
    result = predict(params, impact_speed=u0)
    assert result.final_depth == pytest.approx(depth, rel=5e-3)
    assert result.time_to_rest == pytest.approx(time, rel=5e-3)
    assert result.max_speed == pytest.approx(max_speed, rel=5e-3)


@pytest.mark.parametrize("u0", sorted(AREA_WEIGHTED))
def test_figure3_area_weighted_matches_the_reference_table(u0):
    params = load("figure3").updated({"model.traction_integral": "area_weighted"})
    depth, time = AREA_WEIGHTED[u0]
    result = predict(params, impact_speed=u0)
    assert result.final_depth == pytest.approx(depth, rel=5e-3)
    assert result.time_to_rest == pytest.approx(time, rel=5e-3)


def test_figure3_is_the_bundled_default_anchor():
    bundled = load_parameters(SCENARIOS.parent / "params.yaml")
    assert load("figure3") == bundled


def test_figure4_geometry_and_mass_follow_notes_item_10():
    params = load("figure4_tyro86")
    assert params.anchor_radius == 0.178
    assert params.anchor_length == pytest.approx(3.56 + 0.178 / 2, abs=1e-12)
    # anchor density 8000 kg/m^3 x Rankine-ovoid volume, rounded to 10 g in the file
    assert params.anchor_mass == pytest.approx(8000.0 * ovoid_volume(0.178, 3.649), abs=0.01)
    assert (params.soil_density, params.soil_adhesion_factor, params.soil_rate_parameter,
            params.soil_strength_gradient) == (1400.0, 0.22, 0.23, 1500.0)


def test_figure5_soil_as_printed_with_the_figure3_anchor():
    params, fig3 = load("figure5_centrifuge"), load("figure3")
    assert (params.anchor_mass, params.anchor_radius, params.anchor_length) == \
        (fig3.anchor_mass, fig3.anchor_radius, fig3.anchor_length)
    assert (params.soil_density, params.soil_adhesion_factor, params.soil_rate_parameter,
            params.soil_strength_gradient) == (2600.0, 0.4, 0.42, 1300.0)
