# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The schema entries of the bearing-friction model (docs/model.md C15, C16).

``model.kind``, ``model.tip_bearing_factor`` and ``model.soil_drag_coefficient`` in the one
schema: defaults, one-line refusals, the uncertainty rule, and the split of the schema
into modules, each name defined in exactly one of them.
"""

import ast
import pathlib

import pytest

from anchor_predictor.model import MODEL_KINDS, SCHEMA, load_parameters
from anchor_predictor.physics import schema
from anchor_predictor.physics.schema.entries import ALL_SPECS, SPECS
from anchor_predictor.physics.schema.specs import ParameterError

from ...helpers import PARAMS_FILE

NO_BAND = {"uncertainty.parameters": [], "uncertainty.cov": []}


@pytest.fixture(scope="module")
def base():
    return load_parameters(PARAMS_FILE).updated(NO_BAND)


def test_defaults_are_the_paper_model_and_the_cited_factors(base):
    assert base.model_kind == "sharma2019" == SPECS["model.kind"].default
    assert SPECS["model.kind"].choices == MODEL_KINDS == ("sharma2019", "bearing_friction")
    assert base["model.tip_bearing_factor"] == 12.0
    assert base["model.soil_drag_coefficient"] == 0.24
    assert {"model.kind", "model.tip_bearing_factor",
            "model.soil_drag_coefficient"} <= {s.name for s in SCHEMA}


@pytest.mark.parametrize("changes, message", [
    ({"model.kind": "true1976"}, "model.kind = 'true1976': must be one of 'sharma2019', "
                                 "'bearing_friction'"),
    ({"model.kind": 1.0}, "model.kind = 1.0: must be one of"),
    ({"model.tip_bearing_factor": -1.0}, "model.tip_bearing_factor = -1.0: must be a finite "
                                         "number >= 0 and <= 100"),
    ({"model.tip_bearing_factor": float("nan")}, "model.tip_bearing_factor = nan"),
    ({"model.soil_drag_coefficient": -0.1}, "model.soil_drag_coefficient = -0.1: must be a "
                                            "finite number >= 0 and <= 10"),
    ({"model.soil_drag_coefficient": "big"}, "model.soil_drag_coefficient = 'big'"),
])
def test_bad_values_are_refused_in_one_line(base, changes, message):
    with pytest.raises(ParameterError) as info:
        base.updated(changes)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("name", ["model.tip_bearing_factor", "model.soil_drag_coefficient"])
def test_bearing_friction_factors_vary_only_under_that_model(base, name):
    band = {"uncertainty.parameters": [name], "uncertainty.cov": [0.2]}
    with pytest.raises(ParameterError, match=f"{name} cannot be varied with model.kind = "
                                             "sharma2019"):
        base.updated(band)
    varied = base.updated({**band, "model.kind": "bearing_friction"})
    assert varied.uncertainty_parameters == (name,)


def _definitions(module_path):
    """Return the names a module defines at its top level (not those it imports)."""
    tree = ast.parse(module_path.read_text(encoding="utf-8"))
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            names |= {t.id for t in targets if isinstance(t, ast.Name)}
    return names


def test_the_split_schema_defines_every_name_once():
    # The schema's one place: each of its names has exactly one home module in
    # physics/schema/ (no re-export front holds a second copy of it).
    homes = {path.stem: _definitions(path)
             for path in pathlib.Path(schema.__path__[0]).glob("*.py")}
    for name in ("SCHEMA", "SPECS", "ALL_SPECS", "UNCERTAINTY_SCHEMA", "UNCERTAINTY_VARIABLE",
                 "PROFILE_MAX_POINTS", "FIN_MAX_COUNT", "UNUSED_WITH_PROFILE", "Parameters",
                 "ParameterSpec", "IntegerSpec", "ArraySpec", "make_parameters", "flatten",
                 "requirement", "check_profile", "check_consistency", "check_uncertainty",
                 "check_correlation", "has_profile", "has_fins", "fin_volume", "short_repr"):
        assert len([m for m, names in homes.items() if name in names]) == 1, name
    assert list(ALL_SPECS)[:len(SCHEMA)] == [s.name for s in SCHEMA]
