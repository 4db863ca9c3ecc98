# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The finned DPA scenario (config/scenarios/finned_dpa.yaml) and its figure script.

The scenario loads with its fins and its per-decade rate law, predicts to rest, and
its fins make it stop shallower than the same anchor without them, from every start
state; the figure script's fins' force is held to the closed form of docs/model.md C12
for the linear strength, worked out here by hand, and its share of the resistance to
zero before the fins reach the mudline.
"""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

from anchor_predictor.model import load_parameters, predict

from ...helpers import REPO

SCENARIO = REPO / "config" / "scenarios" / "finned_dpa.yaml"
SCRIPT = REPO / "scripts" / "finned_dpa_figure.py"


@pytest.fixture(scope="module")
def params():
    return load_parameters(SCENARIO)


@pytest.fixture(scope="module")
def figure():
    spec = importlib.util.spec_from_file_location("finned_dpa_figure", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_scenario_is_a_finned_anchor_with_a_per_decade_rate_law(params):
    assert params.anchor_fin_count == 4 and params.soil_rate_law == "log10"
    assert params.anchor_fin_offset + params.anchor_fin_length == params.anchor_length
    assert params.anchor_padeye_offset == params.anchor_length


@pytest.mark.parametrize("start", [{"impact_speed": 0.0}, {"impact_speed": 20.0},
                                   {"drop_height": 30.0}, {"drop_height": 75.0}],
                         ids=["U0=0", "U0=20", "H=30", "H=75"])
def test_fins_stop_it_shallower_than_the_same_anchor_without(params, start):
    finned = predict(params, **start)
    finless = predict(params.updated({"anchor.fin_count": 0}), **start)
    for result in (finned, finless):
        assert np.isfinite(result.final_depth) and result.profile.speed[-1] == 0.0
    # Deep enough for the fins to act (their leading edge is 9 m behind the tip).
    assert finned.final_depth > params.anchor_fin_offset
    assert finned.final_depth < finless.final_depth


def closed_form_fin_force(p, tip_depth):
    """F_b + F_s (N) at R_f = 1 of docs/model.md C12 for s_u = s_u0 + k z, by hand."""
    e = tip_depth - p.anchor_fin_offset
    if e <= 0.0:
        return 0.0
    su0, k = p.soil_mudline_strength * p.soil_strength_scale, \
        p.soil_strength_gradient * p.soil_strength_scale
    low = max(0.0, e - p.anchor_fin_length)
    integral = su0 * (e - low) + 0.5 * k * (e * e - low * low)
    n, w = p.anchor_fin_count, p.anchor_fin_span
    return (n * 2.0 * w * p.soil_adhesion_factor * integral
            + n * p.anchor_fin_bearing_factor * w * p.anchor_fin_thickness * (su0 + k * e))


def test_figure_fin_share(params, figure):
    finned, _ = figure.predictions(params, 75.0)
    depth, share = figure.fin_share(params, finned)
    assert np.all(share[depth <= params.anchor_fin_offset] == 0.0)
    deep = depth > params.anchor_fin_offset + 1.0
    assert np.all((share[deep] > 0.0) & (share[deep] < 1.0))
    # At rest R_f = 1: the share is the closed-form fins' force over the resistance.
    pr = finned.profile
    total = pr.normal_force[-1] + pr.shear_force[-1]
    assert share[-1] == pytest.approx(
        closed_form_fin_force(params, finned.final_depth) / total, rel=1e-9)


def test_figure_script_writes_the_png(params, figure, tmp_path, capsys):
    out = tmp_path / "fig" / "finned_dpa.png"
    assert figure.main(["--out", str(out), "--drop-height", "30"]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    printed = capsys.readouterr().out
    finned = predict(params, drop_height=30.0)
    assert f"rest {finned.final_depth:.2f} m" in printed
