# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Site profiles of issue 19, items 3-5: what is required, the tail, the density rule.

A profile makes soil.strength_gradient unnecessary (item 3); below the last point the
strength never decreases (item 4, docs/model.md C14), checked against the same profile
with its held value written out as an explicit deeper point; every profile density
must exceed the water's, the rule of soil.density (item 5).
"""

import io
import json
import textwrap

import numpy as np
import pytest

from anchor_predictor import bags, replay
from anchor_predictor.cli import predict as predict_cli
from anchor_predictor.model import PredictionError, load_parameters, predict
from anchor_predictor.parameter_files import parameters_from_yaml_text
from anchor_predictor.physics.schema.entries import SCHEMA
from anchor_predictor.physics.schema.parameters import make_parameters
from anchor_predictor.physics.schema.specs import ParameterError
from anchor_predictor.physics.soil.profile import SoilProfile
from anchor_predictor.sim import drop as drop_simulation
from anchor_predictor.tracking import Settings, Tracker
from anchor_predictor.tracking.health import BEYOND_PROFILE
from anchor_predictor.tracking.status import WARN

from ...cli_run import run_main
from ...helpers import PARAMS_FILE, REPO

# A stiffening profile whose last segment falls (30 kPa at 20 m, 25 kPa at 30 m): the
# continued line reaches 0 at 80 m and then goes negative.
FALLING = {"soil.profile_depth": [0.0, 20.0, 30.0],
           "soil.profile_strength": [0.0, 30000.0, 25000.0]}
# The same with the held value written out: constant 25 kPa from 30 m to 400 m.
EXPLICIT = {"soil.profile_depth": [0.0, 20.0, 30.0, 400.0],
            "soil.profile_strength": [0.0, 30000.0, 25000.0, 25000.0]}
ONLY_PROFILE = textwrap.dedent("""\
    /**:
      ros__parameters:
        anchor: {mass: 100000.0, radius: 0.6, length: 15.3}
        soil:
          density: 2000.0
          adhesion_factor: 0.4
          rate_parameter: 0.2
          profile_depth: [0.0, 30.0]
          profile_strength: [1000.0, 46000.0]
    """)


def run(*args):
    """Run anchor-predict's main() in this process (cli/test_predict.py runs the script)."""
    return run_main(predict_cli.main, "anchor-predict", args)


def with_soil(lines: str) -> str:
    """Return config/params.yaml with ``lines`` added to its soil block."""
    text = PARAMS_FILE.read_text()
    assert text.count("    soil:\n") == 1
    return text.replace("    soil:\n", "    soil:\n" + lines)


@pytest.fixture(scope="module")
def base():
    return load_parameters(PARAMS_FILE)


# -- item 3: no strength_gradient needed with a profile -------------------------------

def test_a_profile_needs_no_strength_gradient_and_it_changes_nothing(base):
    flat = parameters_from_yaml_text(ONLY_PROFILE)
    assert "soil.strength_gradient" not in flat and "soil.mudline_strength" not in flat
    alone = make_parameters(flat)
    stated = make_parameters({**flat, "soil.strength_gradient": 1500.0,
                              "soil.mudline_strength": 2000.0})
    for u0 in (0.0, 10.0, 25.0):
        a, b = predict(alone, impact_speed=u0), predict(stated, impact_speed=u0)
        assert a.final_depth == b.final_depth and a.time_to_rest == b.time_to_rest
    # Without a profile it stays required, and the message says when it is.
    del flat["soil.profile_depth"], flat["soil.profile_strength"]
    with pytest.raises(ParameterError, match=r"^soil.strength_gradient: required parameter "
                       r"is missing without a site profile \(soil.profile_\*\)"):
        make_parameters(flat)
    with pytest.raises(ParameterError, match="soil.strength_gradient: required"):
        make_parameters({**flat, "soil.profile_depth": []})


def test_anchor_predict_takes_a_file_with_only_the_profile(tmp_path):
    path = tmp_path / "only_profile.yaml"
    path.write_text(ONLY_PROFILE)
    proc = run("--params-file", path, "--impact-speed", 10, "--json")
    assert proc.returncode == 0, proc.stderr
    expected = predict(load_parameters(path), impact_speed=10.0)
    assert json.loads(proc.stdout)["final_depth_m"] == expected.final_depth
    help_lines = run("--help").stdout.splitlines()
    # The parameter list of the epilog: "    name    allowed; required".
    required = [s.name for s in SCHEMA if s.default is None]
    assert "soil.strength_gradient" in required
    for name in required:
        (line,) = [ln for ln in help_lines if ln.startswith(f"    {name} ")]
        assert line.endswith("; required") is (name != "soil.strength_gradient"), line
    table = (REPO / "docs" / "ros_interface.md").read_text()
    assert "| `soil.strength_gradient` | Pa/m | required without a site profile |" in table


# -- item 4: the tail never falls ------------------------------------------------------

def test_below_a_falling_last_segment_the_strength_is_held(base):
    prof = SoilProfile.from_parameters(base.updated(FALLING))
    assert prof.tail_held
    deep = np.array([30.0, 31.0, 80.0, 200.0, 1000.0])
    assert np.all(prof.strength_at(deep) == 25000.0)
    assert np.all(prof.strength_slope_at(deep) == 0.0)
    # Inside the data the falling segment itself is kept.
    assert prof.strength_at(25.0) == pytest.approx(27500.0, rel=1e-15)
    # A rising last segment still continues with its gradient.
    rising = SoilProfile.from_parameters(base.updated({
        "soil.profile_depth": [0.0, 20.0, 30.0],
        "soil.profile_strength": [0.0, 25000.0, 30000.0]}))
    assert not rising.tail_held
    assert rising.strength_at(50.0) == pytest.approx(40000.0, rel=1e-14)
    # strength_scale scales the held value too.
    scaled = SoilProfile.from_parameters(base.updated({**FALLING,
                                                       "soil.strength_scale": 2.0}))
    assert scaled.tail_held and scaled.strength_at(100.0) == 50000.0


@pytest.mark.parametrize("u0", [5.0, 20.0, 40.0])
def test_prediction_below_a_falling_profile_equals_the_explicit_held_one(base, u0):
    held = predict(base.updated(FALLING), impact_speed=u0)
    explicit = predict(base.updated(EXPLICIT), impact_speed=u0)
    # (Before: the strength went negative below 80 m and the anchor ran away, "no rest
    # within 1000 m of soil (soil too weak?)".)
    assert held.final_depth == pytest.approx(explicit.final_depth, rel=1e-5)
    assert held.time_to_rest == pytest.approx(explicit.time_to_rest, rel=1e-5)
    assert held.final_depth > 30.0 and held.beyond_profile
    assert not explicit.beyond_profile       # its data reach 400 m


def test_anchor_predict_warns_that_the_held_strength_is_extrapolated(tmp_path, base):
    path = tmp_path / "falling.yaml"
    path.write_text(with_soil("      profile_depth: [0.0, 20.0, 30.0]\n"
                              "      profile_strength: [0.0, 30000.0, 25000.0]\n"))
    assert load_parameters(path).soil_profile_depth == (0.0, 20.0, 30.0)
    proc = run("--params-file", path, "--impact-speed", 20)
    assert proc.returncode == 0, proc.stderr
    (warning,) = [ln for ln in proc.stdout.splitlines() if "WARNING" in ln]
    assert "below the last point of the site profile" in warning
    assert "below 30 m it is held at its last value, 25000 Pa" in warning
    # A rising tail is extrapolated too, and said so, but not held.
    layered = REPO / "config" / "scenarios" / "layered_site.yaml"
    (warning,) = [ln for ln in run("--params-file", layered, "--impact-speed", 30)
                  .stdout.splitlines() if "WARNING" in ln]
    assert "extrapolated" in warning and "held" not in warning


def test_the_node_status_and_the_replay_summary_say_the_strength_is_held(base, tmp_path):
    site = base.updated(FALLING)
    truth = predict(site, drop_height=12.0, speed=0.0)
    assert truth.beyond_profile
    tracker = Tracker(site, Settings())
    now = 1_700_000_000 * 10**9
    tracker.speed(now, 0.0, now)
    tracker.height(now, 12.0, now)
    request, prediction, error = tracker.run_pending()
    assert prediction.final_depth == truth.final_depth and not error
    status = tracker.status(now)
    assert status.level == WARN and status.message.startswith(BEYOND_PROFILE)
    assert status.message.endswith("below 30 m it is held at its last value, 25000 Pa, as "
                                   "the profile's last segment falls (docs/model.md C14)")
    # anchor-replay's summary of a recorded drop on that site.
    drop = drop_simulation.simulate_drop(site, drop_height=12.0, hang_time=1.0,
                                         rest_time=0.5, soil_time=0.2, imu_offset=0.047,
                                         start_ns=now, seed=3)
    bags.write_simulated_drop(drop, tmp_path / "held_bag")
    run = replay.replay(tmp_path / "held_bag", base)
    assert run.final.prediction.beyond_profile
    out = io.StringIO()
    replay.print_summary(run, out, PARAMS_FILE)
    warnings = [ln for ln in out.getvalue().splitlines() if "WARNING" in ln]
    assert warnings and all("held at its last value, 25000 Pa" in w for w in warnings)


# -- item 5: the density rule for every profile value ----------------------------------

@pytest.mark.parametrize("density, index", [([1600.0, 500.0, 1800.0], 1),
                                            ([1025.0, 1600.0, 1800.0], 0)])
def test_a_profile_density_not_above_the_water_is_refused(base, density, index):
    site = {"soil.profile_depth": [0.0, 10.0, 20.0],
            "soil.profile_strength": [1000.0, 15000.0, 30000.0]}
    with pytest.raises(ParameterError) as refused:
        base.updated({**site, "soil.profile_density": density})
    message = str(refused.value)
    assert message.startswith(f"soil.profile_density[{index}] = {density[index]:g}: must "
                              "exceed water.density = 1025 kg/m^3")
    assert "\n" not in message
    # The rule of soil.density, which refuses the same value.
    with pytest.raises(ParameterError, match="must exceed water.density"):
        base.updated({"soil.density": density[index]})
    # Just above the water it is accepted; a denser sea then refuses it.
    fine = base.updated({**site, "soil.profile_density": [1600.0, 1026.0, 1800.0]})
    with pytest.raises(ParameterError, match=r"soil.profile_density\[1\] = 1026"):
        fine.updated({"water.density": 1030.0})


def test_anchor_predict_refuses_a_light_profile_density(tmp_path):
    path = tmp_path / "light.yaml"
    path.write_text(with_soil("      profile_depth: [0.0, 10.0]\n"
                              "      profile_strength: [1000.0, 20000.0]\n"
                              "      profile_density: [500.0, 500.0]\n"))
    proc = run("--params-file", path, "--impact-speed", 10)
    assert proc.returncode == 2 and proc.stdout == ""
    assert "soil.profile_density[0] = 500: must exceed water.density" in proc.stderr


def test_a_soil_that_cannot_stop_the_anchor_is_still_an_error(base):
    # A guard on the rule's scope: a zero-strength held tail is still a soil, and a
    # prediction that truly runs away is still an error.
    weak = base.updated({"anchor.mass": 1.0e6, "soil.profile_depth": [0.0, 10.0],
                         "soil.profile_strength": [0.0, 0.0],
                         "soil.profile_density": [1100.0, 1100.0]})
    with pytest.raises(PredictionError, match="does not come to rest"):
        predict(weak, impact_speed=10.0)
