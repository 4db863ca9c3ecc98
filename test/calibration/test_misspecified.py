# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Calibration on fields the model does not share (issue 18; calibration/test_bayes.py).

Three recorded drops of a truth the fitted model cannot represent: the model-adequacy
warning says so, and each held-out drop's true depth lies in its leave-one-out band.
"""

from dataclasses import replace

import pytest

from anchor_predictor.calibration import Noise, fit, leave_one_out
from anchor_predictor.calibration.adequacy import model_adequacy
from anchor_predictor.calibration.noise import DEFAULT_MODEL_ERROR
from anchor_predictor.calibration.synthetic import misspecified_field, simulated_record
from anchor_predictor.model import load_parameters

from ..helpers import PARAMS_FILE


@pytest.fixture(scope="module")
def site():
    return load_parameters(PARAMS_FILE)


def _three_drops(site, kind: str, folder):
    """Return (site file, truth, fitted values, (record, true depth) x 3) of a ``kind`` field."""
    fitted = {"soil.strength_scale": 1.3, "soil.rate_parameter": 0.15,
              "soil.adhesion_factor": 0.3, "anchor.drag_coefficient": 0.9}
    field_site, truth = misspecified_field(site, kind, fitted)
    pairs = [simulated_record(truth, field_site, h, seed=i, folder=folder)
             for i, h in enumerate((20.0, 45.0, 30.0))]
    return field_site, truth, fitted, pairs


def test_a_field_with_the_other_surface_form_warns_and_its_loo_band_covers(site, tmp_path):
    """
    Check a field whose truth integrates the other surface form.

    Three drops of an area-weighted truth fitted with the paper's surface form: the fit
    buys its agreement with a strength scale and adhesion far from the site's prior,
    and the warning says so; the held-out drop's true depth lies in its leave-one-out
    P10-P90, which includes the model error.
    """
    field_site, truth, fitted, pairs = _three_drops(site, "surface form swapped", tmp_path)
    records = [r for r, _ in pairs]
    noise = Noise(model=DEFAULT_MODEL_ERROR)
    warning = model_adequacy(fit(field_site, records, list(fitted), noise))["warning"]
    assert warning is not None and "soil.strength_scale" in warning
    # Drop 1 without its survey: the rows hold out drops 2 and 3 in turn.
    rows = leave_one_out(field_site, [replace(records[0], final_depth=None), *records[1:]],
                         list(fitted), noise)
    assert [r["name"] for r in rows] == [records[1].name, records[2].name]
    for row, (_, true) in zip(rows, pairs[1:]):
        assert row["depth_p10_m"] <= true <= row["depth_p90_m"], (row, true)


def test_a_field_with_fins_the_file_lacks_warns_and_its_loo_band_covers(site, tmp_path):
    """
    Check a field whose anchor carries fins the site file does not know of.

    Three drops of a finned truth (docs/model.md C12) fitted with the finless anchor:
    the fit cannot take the fins' friction up and its residuals say so (reduced
    chi-square beyond its 99th percentile); each held-out drop's true depth lies in
    its leave-one-out P10-P90.
    """
    field_site, truth, fitted, pairs = _three_drops(site, "fins the file lacks", tmp_path)
    assert field_site.anchor_fin_count == 0 and truth.anchor_fin_count == 4
    records = [r for r, _ in pairs]
    noise = Noise(model=DEFAULT_MODEL_ERROR)
    warning = model_adequacy(fit(field_site, records, list(fitted), noise))["warning"]
    assert warning is not None and "reduced chi-square" in warning
    for row, (_, true) in zip(leave_one_out(field_site, records, list(fitted), noise),
                              pairs):
        assert row["depth_p10_m"] <= true <= row["depth_p90_m"], (row, true)
