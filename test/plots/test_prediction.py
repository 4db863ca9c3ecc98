# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""The title of anchor-predict --plot's figure (plots/prediction.py) names the model."""

from anchor_predictor.model import load_parameters
from anchor_predictor.plots import prediction as figure

from ..helpers import PARAMS_FILE


def test_the_title_names_the_model_and_its_own_settings():
    """The paper's model with its traction integral; bearing_friction with N_c and drag."""
    paper = load_parameters(PARAMS_FILE)
    title = figure._title(paper, "impact_speed", None)
    assert "model sharma2019, traction integral: paper" in title
    other = paper.updated({"model.kind": "bearing_friction"})
    title = figure._title(other, "impact_speed", None)
    assert (f"model bearing_friction, $N_c$ = {other.model_tip_bearing_factor:g}, soil drag "
            f"coefficient {other.model_soil_drag_coefficient:g}") in title
    assert "traction integral" not in title
