# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The bearing-friction model (docs/model.md C15, C16) against its reference and closed forms.

The fast path (``physics/models/bearing_friction.py``: closed-form integrals, the hand
Dormand-Prince of ``motion``) is held to the plain reference
(``physics/models/bearing_friction_reference.py``: adaptive quadrature at every
right-hand side, ``solve_ivp``) in linear and layered soil, with and without fins, both
rate laws; and both to closed forms where the soil force has one (constant strength, no
rate effect: the work-energy balance, and with drag the linear ODE in u^2).
"""

import math

import numpy as np
import pytest

from anchor_predictor.model import load_parameters, predict
from anchor_predictor.physics.models import MODELS, declared_model, soil_model
from anchor_predictor.physics.models import solve_reference
from anchor_predictor.physics.models.bearing_friction.reference import DirectBearingFriction
from anchor_predictor.physics.models.bearing_friction.resistance import BearingFrictionResistance
from anchor_predictor.physics.prediction.predictor import predictor
from anchor_predictor.physics.prediction.start import PredictionError
from anchor_predictor.physics.schema.entries import MODEL_KINDS

from ....helpers import PARAMS_FILE, REPO

LAYERED = REPO / "config" / "scenarios" / "layered_site.yaml"
BF = {"model.kind": "bearing_friction"}
NO_BAND = {"uncertainty.parameters": [], "uncertainty.cov": []}
# The T-98-like fins of physics/anchor/test_fins.py, and a mudline strength so that they
# bear at entry.
FINS = {"anchor.fin_count": 4, "anchor.fin_length": 10.0, "anchor.fin_span": 0.9,
        "anchor.fin_thickness": 0.05, "anchor.fin_offset": 5.3}
SITES = {"linear": (PARAMS_FILE, {"soil.mudline_strength": 2000.0}), "layered": (LAYERED, {})}


def site(name: str, **changes):
    path, extra = SITES[name]
    return load_parameters(path).updated({**NO_BAND, **BF, **extra, **changes})


def test_the_registry_has_both_models_as_peers():
    assert set(MODELS) == {"sharma2019", "bearing_friction"}
    p = site("linear")
    assert soil_model(p) is MODELS["bearing_friction"]
    assert isinstance(predictor(p).resistance, BearingFrictionResistance)
    assert isinstance(soil_model(p).reference(p), DirectBearingFriction)


def test_the_registry_loads_one_folder_per_kind_and_refuses_one_without_a_model():
    # The kinds are model.kind's choices; each names the folder that declares its MODEL.
    assert tuple(MODELS) == MODEL_KINDS
    assert all(MODELS[kind].kind == kind for kind in MODEL_KINDS)
    with pytest.raises(ImportError, match=r"models\.base must declare MODEL = SoilModel"):
        declared_model("base")  # a module of the models' shared pieces, no MODEL


@pytest.mark.parametrize("law", ["ln", "log10"])
@pytest.mark.parametrize("fins", [False, True])
@pytest.mark.parametrize("where, speed", [("linear", 20.0), ("layered", 15.0)])
def test_fast_path_agrees_with_the_reference_solver(where, speed, fins, law):
    params = site(where, **{"soil.rate_law": law}, **(FINS if fins else {}))
    fast = predict(params, impact_speed=speed, samples=4001)
    direct = solve_reference(params, speed)
    assert fast.final_depth == pytest.approx(direct.final_depth, rel=1e-4)
    assert fast.time_to_rest == pytest.approx(direct.time_to_rest, rel=1e-4)
    assert fast.max_speed == pytest.approx(direct.max_speed, rel=1e-4)
    # The profile: the fast path's samples at the reference's step instants.
    depth = np.interp(direct.time, fast.time, fast.depth)
    speed_at = np.interp(direct.time, fast.time, fast.speed)
    assert np.max(np.abs(depth - direct.depth)) < 1e-4 * direct.final_depth
    assert np.max(np.abs(speed_at - direct.speed)) < 1e-4 * direct.max_speed


@pytest.mark.parametrize("where", ["linear", "layered"])
@pytest.mark.parametrize("depth", [0.0, 3.0, 4.5, 15.3, 17.0, 40.0])
def test_forces_agree_with_the_reference_pointwise(where, depth):
    params = site(where, **FINS)
    fast = BearingFrictionResistance(params).forces(depth, 12.0)
    direct = DirectBearingFriction(params).forces(depth, 12.0)
    assert np.allclose([float(x) for x in fast], direct, rtol=1e-9, atol=1e-6)


def test_it_differs_from_the_paper_model():
    bf = predict(site("linear"), impact_speed=20.0).final_depth
    paper = predict(site("linear", **{"model.kind": "sharma2019"}), impact_speed=20.0)
    assert abs(bf / paper.final_depth - 1.0) > 0.05


def stop_depth(p, u0: float) -> float:
    """
    Closed-form rest depth with constant s_u and rho_s and no rate effect (lambda = 0).

    Force F(d) = F0 + F1 min(d, L) (tip bearing, then shaft friction and buoyancy growing
    with the embedded length) and drag b u^2: y = u^2 obeys y' + beta y = 2 g - 2 F / m,
    beta = 2 b / m, exactly solvable on [0, L] (F linear) and beyond (F constant).
    """
    m, g, length = p.anchor_mass, p.gravity, p.anchor_length
    area, su, rho = math.pi * p.anchor_radius ** 2, p.soil_mudline_strength, p.soil_density
    f0 = p.model_tip_bearing_factor * area * su
    f1 = p.soil_adhesion_factor * 2.0 * math.pi * p.anchor_radius * su + rho * g * area
    beta = 2.0 * 0.5 * p.model_soil_drag_coefficient * rho * area / m

    def y_first(d):
        if beta == 0.0:
            return u0 ** 2 + 2.0 * g * d - 2.0 * (f0 * d + 0.5 * f1 * d * d) / m
        slope = -2.0 * f1 / (m * beta)
        const = (2.0 * g - 2.0 * f0 / m - slope) / beta
        return const + slope * d + (u0 ** 2 - const) * math.exp(-beta * d)

    from scipy.optimize import brentq
    if y_first(length) <= 0.0:
        return brentq(y_first, 0.0, length, xtol=1e-13)
    y_l, net = y_first(length), 2.0 * g - 2.0 * (f0 + f1 * length) / m
    if beta == 0.0:
        return length + y_l / -net
    return length + math.log((y_l - net / beta) / (-net / beta)) / beta


@pytest.mark.parametrize("changes", [
    # Buoyancy alone (N_c, alpha, C_d zero): a light anchor floats to rest beyond L.
    {"anchor.mass": 25000.0, "model.tip_bearing_factor": 0.0,
     "soil.adhesion_factor": 0.0, "model.soil_drag_coefficient": 0.0},
    # Tip bearing alone on a constant strength (with the buoyancy), stopping inside L.
    {"model.tip_bearing_factor": 12.0, "soil.adhesion_factor": 0.0,
     "model.soil_drag_coefficient": 0.0, "soil.mudline_strength": 150e3},
    # Bearing and friction, stopping beyond L.
    {"soil.mudline_strength": 20e3, "model.soil_drag_coefficient": 0.0},
    # All of it, with the soil drag.
    {"soil.mudline_strength": 20e3, "model.soil_drag_coefficient": 0.8},
])
def test_constant_strength_rest_depth_is_the_closed_form(changes):
    p = site("linear", **{"soil.strength_gradient": 0.0, "soil.rate_parameter": 0.0,
                          **changes})
    want = stop_depth(p, 18.0)
    assert predict(p, impact_speed=18.0).final_depth == pytest.approx(want, rel=1e-6)
    assert solve_reference(p, 18.0).final_depth == pytest.approx(want, rel=1e-6)


def test_work_balances_the_energy_along_the_run():
    """1/2 m u0^2 + m g d_f = the work of the soil's force, for the general (rated) case."""
    p = site("layered", **FINS)
    pred = predict(p, impact_speed=20.0, samples=20001)
    prof = pred.profile
    work = np.trapezoid(prof.normal_force + prof.shear_force, prof.depth)
    energy = 0.5 * p.anchor_mass * 20.0 ** 2 + p.anchor_mass * p.gravity * pred.final_depth
    assert work == pytest.approx(energy, rel=1e-5)


def test_without_soil_resistance_it_cannot_stop():
    p = site("linear", **{"model.tip_bearing_factor": 0.0, "soil.adhesion_factor": 0.0,
                          "model.soil_drag_coefficient": 0.0})
    with pytest.raises(PredictionError, match="does not come to rest"):
        predict(p, impact_speed=10.0)


def test_the_water_phase_is_shared():
    p = site("linear")
    bf, paper = (predict(q, drop_height=30.0) for q in
                 (p, p.updated({"model.kind": "sharma2019"})))
    assert bf.impact_speed == paper.impact_speed
    assert bf.time_to_impact == paper.time_to_impact
    assert bf.final_depth == pytest.approx(predict(p, impact_speed=bf.impact_speed)
                                           .final_depth, rel=1e-9)


def test_a_start_in_the_soil_continues_the_run():
    p = site("layered")
    run = predict(p, impact_speed=20.0, samples=2001)
    k = 700
    again = predict(p, tip_depth=float(run.depth[k]), speed=float(run.speed[k]))
    assert again.final_depth == pytest.approx(run.final_depth, rel=1e-6)


def test_at_rest_where_the_soil_carries_the_weight_it_stays():
    p = site("linear", **{"soil.mudline_strength": 60e3})
    assert predict(p, tip_depth=10.0, speed=0.0).final_depth == 10.0
