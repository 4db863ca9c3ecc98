# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""The parameter schema: files, defaults, and one-line refusals that name what is wrong."""

import math
import textwrap

import pytest

from anchor_predictor.parameter_files import (default_params_path, load_parameters,
                                              parameters_from_yaml_text)
from anchor_predictor.physics.schema.entries import SCHEMA, SPECS, UNCERTAINTY_SCHEMA
from anchor_predictor.physics.schema.parameters import Parameters, make_parameters
from anchor_predictor.physics.schema.specs import ParameterError

from ...fresh_imports import loaded_by
from ...helpers import PARAMS_FILE

GOOD = """
/**:
  ros__parameters:
    anchor: {mass: 100000.0, radius: 0.6, length: 15.3}
    soil: {density: 2000.0, strength_gradient: 1500.0, adhesion_factor: 0.4,
           rate_parameter: 0.2}
"""


def write(tmp_path, text):
    path = tmp_path / "params.yaml"
    path.write_text(textwrap.dedent(text))
    return path


def test_bundled_file_is_the_figure_3_anchor_and_is_found():
    p = load_parameters(PARAMS_FILE)
    assert (p.anchor_mass, p.anchor_radius, p.anchor_length) == (1e5, 0.6, 15.3)
    assert (p.soil_density, p.soil_strength_gradient, p.soil_adhesion_factor,
            p.soil_rate_parameter) == (2000.0, 1500.0, 0.4, 0.2)
    assert default_params_path().samefile(PARAMS_FILE)


def test_defaults_fill_what_the_paper_fixes(tmp_path):
    p = load_parameters(write(tmp_path, GOOD))
    assert p.soil_mudline_strength == 0.0
    assert p.soil_reference_strain_rate == 0.17
    assert p.soil_plastic_radius_ratio == 4.0
    assert p.model_traction_integral == "paper"
    assert p.gravity == 9.81 and p.water_density == 1025.0
    assert p.as_dict()["anchor.mass"] == 1e5 and p["soil.density"] == 2000.0


def test_node_section_overrides_wildcard_and_ros_settings_are_ignored(tmp_path):
    text = GOOD + textwrap.dedent("""
    anchor_predictor:
      ros__parameters:
        use_sim_time: true
        node: {input_timeout: 2.0}
        soil: {density: 1800.0}
    other_node:
      ros__parameters:
        soil: {density: 1.0}
    """)
    p = load_parameters(write(tmp_path, text))
    assert p.soil_density == 1800.0


def test_integers_are_numbers_but_booleans_are_not():
    flat = parameters_from_yaml_text(GOOD)
    assert make_parameters({**flat, "anchor.mass": 100000}).anchor_mass == 1e5
    with pytest.raises(ParameterError, match=r"^anchor.mass = True: must be a finite number "
                                             r"> 0 and <= 1e\+07 \(kg\), not bool$"):
        make_parameters({**flat, "anchor.mass": True})


@pytest.mark.parametrize("name,value,message", [
    ("anchor.mass", -5.0, "anchor.mass = -5.0: must be a finite number > 0 and <= 1e+07 (kg)"),
    ("anchor.mass", float("nan"), "anchor.mass = nan: must be a finite number > 0 and "
                                  "<= 1e+07 (kg)"),
    ("anchor.radius", 0.0, "anchor.radius = 0.0: must be a finite number >= 0.001 and "
                           "<= 10 (m)"),
    ("anchor.length", 1e300, "anchor.length = 1e+300: must be a finite number > 0 and "
                             "<= 500 (m)"),
    ("soil.reference_strain_rate", 1e-320, "soil.reference_strain_rate = 1e-320: must be "
                                           "a finite number >= 1e-06 and <= 1000 (1/s)"),
    ("soil.density", "heavy", "soil.density = 'heavy': must be a finite number > 0 and "
                              "<= 5000 (kg/m^3), not str"),
    ("soil.adhesion_factor", 1.5, "soil.adhesion_factor = 1.5: must be a finite number "
                                  ">= 0 and <= 1"),
    ("soil.strength_gradient", float("inf"), "soil.strength_gradient = inf: must be a "
                                             "finite number >= 0 and <= 1e+06 (Pa/m)"),
    ("soil.plastic_radius_ratio", 1.0, "soil.plastic_radius_ratio = 1.0: must be a finite "
                                       "number > 1 and <= 100"),
    ("model.traction_integral", "exact", "model.traction_integral = 'exact': must be one "
                                         "of 'paper', 'area_weighted'"),
    ("soil.colour", "grey", "soil.colour: unknown parameter (known: anchor.mass,"),
    ("anchor.length", 0.5, "anchor.length = 0.5: must exceed anchor.radius = 0.6 m"),
    ("anchor.mass", 1000.0, "anchor.mass = 1000: must exceed the mass of water it "
                            "displaces, 17163.8 kg"),
])
def test_bad_values_give_one_line_messages(tmp_path, name, value, message):
    flat = parameters_from_yaml_text(GOOD)
    flat[name] = value
    with pytest.raises(ParameterError) as err:
        make_parameters(flat)
    text = str(err.value)
    assert text.startswith(message), text
    assert "\n" not in text


@pytest.mark.parametrize("text,message", [
    ("anchor_predictor: [1, 2", "not valid YAML (line 1)"),
    ("- 1\n- 2\n", "expected a mapping of node names"),
    ("some_node:\n  ros__parameters: {gravity: 9.8}\n", "no section for node "
                                                        "'/anchor_predictor' (sections: "
                                                        "'some_node'; '/**' applies"),
    ("/**:\n  parameters: {}\n",
     "section '/**/parameters' must contain a mapping 'ros__parameters'"),
    ("/**:\n  ros__parameters:\n    anchor: {mass: 1.0e5}\n",
     "anchor.radius: required parameter is missing (must be a finite number >= 0.001 and "
     "<= 10 (m))"),
])
def test_bad_files_are_refused(tmp_path, text, message):
    with pytest.raises(ParameterError) as err:
        load_parameters(write(tmp_path, text))
    assert message in str(err.value)


def test_missing_file(tmp_path):
    with pytest.raises(ParameterError, match="cannot read parameter file"):
        load_parameters(tmp_path / "nope.yaml")


def test_updated_validates_and_keeps_the_original(tmp_path):
    p = load_parameters(write(tmp_path, GOOD))
    q = p.updated({"soil.density": 1500.0})
    assert q.soil_density == 1500.0 and p.soil_density == 2000.0
    with pytest.raises(ParameterError, match="soil.density = -1.0"):
        p.updated({"soil.density": -1.0})


def test_schema_is_complete_and_documented():
    names = [s.name for s in SCHEMA + UNCERTAINTY_SCHEMA]
    assert len(names) == len(set(names)) == len(Parameters.__dataclass_fields__)
    for spec in SCHEMA + UNCERTAINTY_SCHEMA:
        assert spec.description and spec.allowed()
        if spec.default is not None:
            assert spec.validate(spec.default) == spec.default
    assert SPECS["anchor.mass"].unit == "kg" and SPECS["soil.strength_gradient"].unit == "Pa/m"
    assert math.isclose(SPECS["soil.reference_strain_rate"].default, 0.17)


def test_physics_library_imports_without_ros():
    """Check that the model is a pure library: importing (and using) it loads no rclpy."""
    code = ("from anchor_predictor.model import load_parameters, predict; "
            "import anchor_predictor.physics.anchor.water, anchor_predictor.cli.predict, "
            "anchor_predictor.tracking.tracker; "
            f"predict(load_parameters({str(PARAMS_FILE)!r}), drop_height=5.0)")
    loaded = loaded_by(code)
    assert isinstance(loaded, list) and not {"rclpy", "rosbags"} & set(loaded), loaded


def test_parameters_built_directly_are_validated_too():
    good = make_parameters(parameters_from_yaml_text(GOOD))
    fields = {f: getattr(good, f) for f in Parameters.__dataclass_fields__}
    with pytest.raises(ParameterError, match="soil.strength_gradient = -1500.0"):
        Parameters(**{**fields, "soil_strength_gradient": -1500.0})
    with pytest.raises(ParameterError, match="model.traction_integral = 'bogus'"):
        Parameters(**{**fields, "model_traction_integral": "bogus"})
    with pytest.raises(ParameterError, match="anchor.length = 0.5: must exceed"):
        Parameters(**{**fields, "anchor_length": 0.5})
    assert Parameters(**{**fields, "anchor_mass": 100000}).anchor_mass == 1e5
