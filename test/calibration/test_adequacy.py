# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The model-adequacy test's chi-square threshold (calibration/adequacy.py).

The warning fires when the reduced chi-square passes its 99th percentile: held at the
percentile itself, so that a loosened (99.99th) or tightened threshold fails.
"""

from dataclasses import replace

import pytest
from scipy.stats import chi2

from anchor_predictor.calibration import Noise, fit
from anchor_predictor.calibration.adequacy import model_adequacy
from anchor_predictor.calibration.noise import DEFAULT_MODEL_ERROR
from anchor_predictor.calibration.synthetic import table_records
from anchor_predictor.model import load_parameters

from ..helpers import PARAMS_FILE


@pytest.fixture(scope="module")
def result():
    """Fit the strength scale to three drops of the site itself (no site prior)."""
    site = load_parameters(PARAMS_FILE)
    records, _ = table_records(site, (10.0, 40.0, 160.0), seed=5)
    out = fit(site, records, ["soil.strength_scale"], Noise(model=DEFAULT_MODEL_ERROR))
    assert not out.prior.names and model_adequacy(out)["warning"] is None
    return out


@pytest.mark.parametrize("dof", [1, 2, 7, 40])
@pytest.mark.parametrize("quantile, fires", [
    (0.98, False), (0.99 - 1e-9, False), (0.99 + 1e-9, True), (0.995, True),
    (0.999, True), (0.9998, True)])
def test_the_warning_fires_past_the_99th_percentile_of_chi_square(
        result, dof, quantile, fires):
    """A chi-square at ``quantile`` of its distribution for ``dof`` warns past 0.99."""
    at = replace(result, chi2=float(chi2.ppf(quantile, dof)), dof=dof)
    adequacy = model_adequacy(at)
    assert adequacy["chi2_99_reduced"] == pytest.approx(chi2.ppf(0.99, dof) / dof,
                                                        rel=1e-12)
    assert (adequacy["warning"] is not None) == fires, (dof, quantile, adequacy)
    if fires:
        assert "reduced chi-square" in adequacy["warning"]
        assert "99th percentile" in adequacy["warning"]
        assert f"for {dof} degrees of freedom" in adequacy["warning"]
