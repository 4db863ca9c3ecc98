# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Tests of the calibration library against known truth (the command: cli/test_calibrate.py).

The truth: synthetic installations made by the drop simulation on parameters that differ from
the site file by tens of percent.

Fast paths here (tables, few seeds, a few bags); the coverage study over many seeds is
scripts/calibration_coverage.py (docs/calibration.md).
"""

import importlib
import shutil
from pathlib import Path

import numpy as np
import pytest

from anchor_predictor.calibration import (CalibrationError, DropRecord, Noise, RecordError,
                                          fit, parse_drop_argument, predicted_depth,
                                          read_table, record_from_bag, write_calibrated)
from anchor_predictor.calibration.fit import build_whitener
from anchor_predictor.calibration.noise import PathPoints, Whitener
from anchor_predictor.calibration.report import uncertainty_names
from anchor_predictor.calibration.residuals import compare, misfit
from anchor_predictor.calibration.synthetic import (NOISE_FREE, simulated_record,
                                                    table_records)
from anchor_predictor.model import load_parameters, predict
from anchor_predictor.physics.prediction.predictor import predictor

from ..calibration_cases import FIELD, HEIGHTS, TABLE_FIT, TRUTH, write_table
from ..helpers import PARAMS_FILE


@pytest.fixture(scope="module")
def site():
    return load_parameters(PARAMS_FILE)


@pytest.fixture(scope="module")
def truth(site):
    return site.updated(TRUTH)


@pytest.fixture(scope="module")
def table_truth(site):
    """Return the truth of the tables: it differs in the two fitted parameters only."""
    return site.updated({n: TRUTH[n] for n in TABLE_FIT})


# --- the fit, from final depths -------------------------------------------------------

def test_table_noise_free_recovers_truth_to_1_percent(site, table_truth):
    truth = table_truth
    records, _ = table_records(truth, HEIGHTS, depth_noise=0.0)
    result = fit(site, records, TABLE_FIT)
    for name in result.names:
        assert result.identifiable[name]
        assert result.estimate[name] == pytest.approx(truth[name], rel=0.01)
    # The fitted model reproduces the data it was given.
    for f in result.after:
        assert abs(f.final_residual) < 0.01


def test_table_coverage_of_standard_errors(site, table_truth):
    """
    Check that the table path's standard errors cover the truth.

    Over seeds, (estimate - truth) / SE behaves as a standard normal: about 68 % within one SE and
    a mean square near 1 (a factor 2 wrong in the SE would give about 38 % or 95 %, and a mean
    square of 4 or 0.25).
    """
    name = "soil.strength_scale"
    truth = site.updated({name: TRUTH[name]})
    z = []
    for seed in range(24):
        records, _ = table_records(truth, HEIGHTS, seed=seed, depth_noise=0.2)
        result = fit(site, records, [name], Noise(depth=0.2))
        z.append((result.estimate[name] - truth[name]) / result.standard_error[name])
    z = np.array(z)
    assert 0.45 <= np.mean(np.abs(z) <= 1.0) <= 0.9
    assert 0.4 <= np.mean(z ** 2) <= 1.9


def test_single_impact_speed_strength_and_rate_not_identifiable(site, truth):
    """
    Refuse strength with rate from final depths at one impact speed.

    They cannot be separated there: warned, no value reported, the site value kept.
    """
    depth = predict(truth, impact_speed=20.0).final_depth
    records = [DropRecord(f"d{i}", impact_speed=20.0, final_depth=depth + e)
               for i, e in enumerate((0.1, -0.15, 0.05, 0.0))]
    result = fit(site, records, ["soil.strength_scale", "soil.rate_parameter"])
    assert not all(result.identifiable.values())
    for name, ok in result.identifiable.items():
        if not ok:
            assert result.fitted[name] is None and result.standard_error[name] is None
            assert result.params[name] == site[name]
            assert name in result.reasons
    # Either parameter alone is identified by the same data, and fits the depth.
    alone = fit(site, records, ["soil.rate_parameter"])
    assert alone.identifiable["soil.rate_parameter"]
    assert abs(predict(alone.params, impact_speed=20.0).final_depth - depth) < 0.1


def test_strength_scale_and_gradient_degenerate_without_mudline_strength(site, table_truth):
    """
    Refuse strength scale with gradient when the mudline strength is 0.

    With s_u0 = 0 the scale and the gradient multiply the same profile: the data can never separate
    them, whatever the drops.
    """
    records, _ = table_records(table_truth, HEIGHTS, depth_noise=0.0)
    result = fit(site, records, ["soil.strength_scale", "soil.strength_gradient"])
    assert not all(result.identifiable.values())


def test_fit_refuses_bad_names(site):
    records = [DropRecord("a", impact_speed=20.0, final_depth=40.0)]
    with pytest.raises(CalibrationError, match="soil.density: cannot be fitted"):
        fit(site, records, ["soil.density"])
    with pytest.raises(CalibrationError, match="named twice"):
        fit(site, records * 3, ["soil.rate_parameter", "soil.rate_parameter"])
    with pytest.raises(CalibrationError, match="1 measurements for 2"):
        fit(site, records, ["soil.rate_parameter", "soil.adhesion_factor"])


def test_fit_refuses_an_embedment_beyond_the_anchors_bound(site):
    """A --drop BAG=EMBEDMENT or table depth deeper than 10 anchor lengths, in metres."""
    bound = 10 * site.anchor_length
    records = [DropRecord("bag1", drop_height=20.0, final_depth=39.5),
               DropRecord("bag2", drop_height=45.0, final_depth=4570.0)]
    with pytest.raises(RecordError, match=r"^bag2: surveyed embedment 4570 m is beyond the "
                       rf"physical bound of {bound:g} m .* in mm 4\.57 m\)$"):
        fit(site, records, ["soil.strength_scale"])
    deep = site.updated({"anchor.length": 30.0})     # the bound follows the anchor
    fit(deep, [records[0], DropRecord("bag3", drop_height=45.0, final_depth=bound + 1.0)],
        ["soil.strength_scale"])


# --- the error model ------------------------------------------------------------------

def test_whitener_white_noise_only_divides_by_sigma():
    n = Noise(speed=0.04, bias=0.0, drift=0.0, height=0.0, release=0.0)
    pts = PathPoints(np.array([0.5, 1.0]), np.array([0.3, 0.2]), np.array([2.0, 2.05]),
                     np.array([-5.0, -6.0]), np.zeros(4), 1.9)
    w = Whitener(n, pts)
    # Only the soil points' dead reckoning couples them (integrated white noise).
    np.testing.assert_allclose(w.covariance[:2, :2], 0.04 ** 2 * np.eye(2))
    r = np.array([0.04, -0.08, 0.0, 0.0])
    np.testing.assert_allclose(w(r)[:2], [1.0, -2.0])


def test_whitener_bias_is_one_degree_of_freedom():
    """
    Count a pure bias along the path as one degree of freedom.

    A residual that is exactly a bias b along the path (speed error b, dead-reckoned depth error b
    tau) costs (b / sigma_b)^2 when the other errors are small.
    """
    n = Noise(speed=1e-4, bias=0.03, drift=0.0, height=0.0, release=0.0)
    t_soil = np.arange(20) * 0.05 + 3.0
    slope = -np.linspace(1.0, 20.0, 20)
    pts = PathPoints(np.array([1.0, 2.0]), np.array([0.5, 0.4]), t_soil, slope,
                     np.zeros(22), 2.9)
    b = 0.06
    r = np.concatenate([[b, b], b * (1 - slope * (t_soil - 2.9))])
    chi2 = float(np.sum(Whitener(n, pts)(r) ** 2))
    assert chi2 == pytest.approx((b / 0.03) ** 2, rel=0.05)


# --- records --------------------------------------------------------------------------

def test_table_reading_errors(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("speed,final_depth_m\n20,40\n")
    with pytest.raises(RecordError, match="must have final_depth_m and one of"):
        read_table(bad)
    neg = write_table(tmp_path / "neg.csv", [(20.0, -1.0)], "impact_speed_m_s")
    with pytest.raises(RecordError, match="line 2: final_depth_m = '-1.0'"):
        read_table(neg)
    good = write_table(tmp_path / "good.csv", [(20.0, 40.0), (30.0, 45.5)])
    rows = read_table(good)
    assert [r.drop_height for r in rows] == [20.0, 30.0]
    assert [r.final_depth for r in rows] == [40.0, 45.5]
    assert parse_drop_argument("a/b=37.2") == (Path("a/b"), 37.2)
    assert parse_drop_argument("a/b") == (Path("a/b"), None)
    with pytest.raises(RecordError, match="EMBEDMENT_M"):
        parse_drop_argument("a/b=deep")


# --- recorded drops, through the node's tracker --------------------------------------

def test_a_bag_that_cannot_be_read_is_named_once(site, tmp_path):
    """A bag whose storage file is missing: the bag named once, then why (issue 31)."""
    bag = tmp_path / "d1trunc"
    bag.mkdir()
    shutil.copy(FIELD / "drop1" / "metadata.yaml", bag)
    with pytest.raises(RecordError) as refused:
        record_from_bag(bag, site)
    assert str(refused.value).startswith(f"{bag}: cannot open the bag ("), refused.value


def test_record_from_a_field_bag_matches_its_truth(site, truth):
    """
    Check what the tracker reads from a field bag against its truth.

    The bag is a bundled one: the release height, the measured speeds along the true path, the
    dead-reckoned depths inside the true penetration.
    """
    record = record_from_bag(FIELD / "drop1", site)
    assert record.final_depth is None and record.drop_height == pytest.approx(20.0, abs=0.1)
    true = predict(truth, drop_height=20.0, samples=2001, water_samples=1001)
    prof = true.profile
    water, soil = prof.phase == "water", prof.phase == "soil"
    expected = np.interp(-record.water_height, prof.depth[water], prof.speed[water])
    assert np.max(np.abs(record.water_speed - expected)) < 0.2      # noise + drift
    assert np.all(np.diff(record.water_height) < 0)
    assert record.measured_impact_speed == pytest.approx(true.impact_speed, abs=0.2)
    assert 0.0 <= record.soil_depth.min() and record.soil_depth.max() < true.final_depth
    assert np.all(record.soil_speed >= 5.0)
    expected = np.interp(record.soil_depth, prof.depth[soil], prof.speed[soil])
    assert np.median(np.abs(record.soil_speed - expected)) < 0.2
    assert record.count == record.water_height.size + 1 + record.soil_depth.size
    assert np.all(np.diff(record.soil_time) > 0) and record.reckon_start < record.soil_time[0]


@pytest.mark.parametrize("drop", ["drop1", "drop3"])
def test_a_record_is_the_one_of_the_replay_that_predicts(drop):
    """
    Check that the record, taken from a replay that predicts nothing, is that of one that does.

    The tracker's accepted inputs, resets and dead reckoning do not depend on its
    predictions: every field of the record is the same, array for array, on the site
    file with its uncertainty.* (whose bands the predicting replay also computes, here
    on 1024 samples instead of the file's 16384: what they hold is not compared).
    """
    from dataclasses import fields

    from anchor_predictor.calibration.records import record_from_run
    from anchor_predictor.replay import replay

    bag = FIELD / drop
    site = load_parameters(FIELD / "site.yaml").updated({"uncertainty.samples": 1024})
    assert site.uncertainty_parameters
    full = replay(bag, site)
    assert full.predictions and full.bands
    quick = replay(bag, site, predictions=False)
    assert not quick.records and not quick.bands
    assert (quick.heights, quick.speeds, quick.resets) == (full.heights, full.speeds,
                                                           full.resets)
    expected, record = record_from_run(full, drop, 41.0), record_from_bag(bag, site, None, 41.0)
    for f in fields(expected):
        a, b = getattr(expected, f.name), getattr(record, f.name)
        assert np.array_equal(a, b) if isinstance(a, np.ndarray) else a == b, f.name


def test_noise_free_recordings_recover_truth_to_1_percent(site, truth, tmp_path):
    """
    Recover the truth to 1 % from noise-free recordings.

    Ideal sensors (no noise, no heave, exact survey) at the simulator's 10 Hz altimeter / 20 Hz
    IMU, through bags and the tracker: the four parameters to 1 % from three drops (measured:
    within 0.7 %, the rest is the 20 Hz sampling of the dead reckoning, docs/calibration.md).
    """
    records = [simulated_record(truth, site, h, seed=i, sensors=NOISE_FREE,
                                survey_noise=0.0, folder=tmp_path)[0]
               for i, h in enumerate((20.0, 45.0, 30.0))]
    result = fit(site, records, list(TRUTH))
    for name in TRUTH:
        assert result.identifiable[name]
        assert result.estimate[name] == pytest.approx(truth[name], rel=0.01), name


@pytest.fixture(scope="module")
def noisy_drops(site, truth, tmp_path_factory):
    """Four noisy recorded drops of the truth: (record, true final depth) each."""
    folder = tmp_path_factory.mktemp("drops")
    return [simulated_record(truth, site, h, seed=i, folder=folder)
            for i, h in enumerate((20.0, 45.0, 30.0, 35.0))]


@pytest.fixture(scope="module")
def noisy_fit(site, noisy_drops):
    """Return the four parameters fitted on the first three noisy drops (made once)."""
    return fit(site, [r for r, _ in noisy_drops[:3]], list(TRUTH))


def test_noisy_recordings_truth_within_errors_and_fourth_drop_in_band(site, truth,
                                                                      noisy_drops, noisy_fit):
    """
    Recover the truth from noisy recordings and predict the fourth drop.

    Noisy sensors and survey: fitted on three drops, the truth lies within a few standard errors,
    and the fourth drop's true final depth in the predicted band.
    """
    pairs = noisy_drops
    records = [r for r, _ in pairs]
    result = noisy_fit
    for name in TRUTH:
        assert result.identifiable[name]
        z = (result.estimate[name] - truth[name]) / result.standard_error[name]
        assert abs(z) < 3.0, (name, z)
    band = predicted_depth(result, records[3])
    assert band.p10 <= pairs[3][1] <= band.p90
    # And much closer than the site file's prediction.
    site_depth = predict(site, drop_height=35.0).final_depth
    assert abs(band.final_depth - pairs[3][1]) < 0.2 * abs(site_depth - pairs[3][1])


def test_fourth_drop_in_the_calibrated_files_band(site, noisy_drops, noisy_fit, tmp_path):
    """
    Hold the calibrated file's own band to the fourth drop's truth.

    The band is model.predict_band on the file's uncertainty.* block (issue 11); it must contain
    the fourth drop's true final depth.
    """
    model = importlib.import_module("anchor_predictor.model")
    if not hasattr(model, "predict_band") or not uncertainty_names():
        pytest.skip("predict_band / uncertainty.* (issue 11) not in this build")
    records = [r for r, _ in noisy_drops]
    result = noisy_fit
    out = tmp_path / "calibrated.yaml"
    write_calibrated(PARAMS_FILE, result, out)
    params = load_parameters(out).updated({"uncertainty.samples": 2048})
    assert set(params["uncertainty.parameters"]) == set(TRUTH)
    band = model.predict_band(params, drop_height=records[3].drop_height)
    assert band.final_depth_p10 <= noisy_drops[3][1] <= band.final_depth_p90


def test_the_solvers_misfit_is_the_comparisons_own(site, truth, noisy_drops):
    """
    Hold the solver's cheap misfit to compare(), number for number.

    On recorded drops (water, impact and soil speeds, a survey) and on table rows (a
    drop height or an impact speed, a survey): the same residuals, bit for bit, at the
    site's and at other parameters; and Predictor.motion gives what predict gives.
    """
    table = [DropRecord("h", drop_height=12.0, final_depth=40.0),
             DropRecord("u", impact_speed=18.0, final_depth=40.0),
             DropRecord("m", drop_height=0.0, final_depth=30.0)]
    for params in (site, truth):
        for record in [r for r, _ in noisy_drops[:2]] + table:
            full, cheap = compare(params, record), misfit(params, record)
            # compare's predictions are kept by parameter set and start: each its own.
            assert full.predicted_final_depth == predict(params, **record.start).final_depth
            assert cheap.final_residual == full.final_residual
            assert cheap.predicted_impact_speed == full.predicted_impact_speed
            assert cheap.impact_residual == full.impact_residual
            np.testing.assert_array_equal(cheap.path_residual, full.path_residual)
            # A table row's whitening is built without a prediction: nothing to whiten.
            assert build_whitener(params, record, Noise()).size == full.path_residual.size
    assert noisy_drops[0][0].soil_depth.size and noisy_drops[0][0].water_height.size
    for start in (dict(drop_height=20.0), dict(impact_speed=18.0), dict(drop_height=0.0),
                  dict(tip_depth=5.0, speed=3.0)):
        pred = predict(truth, samples=51, water_samples=21, **start)
        soil = pred.profile.phase == "soil"
        for samples in (51, None):
            motion = predictor(truth).motion(samples=samples, water_samples=21, **start)
            assert motion.final_depth == pred.final_depth
            assert motion.impact_speed == pred.impact_speed
            arrays = (motion.water_depth, motion.water_speed, motion.soil_depth,
                      motion.soil_speed)
            if samples is None:
                assert all(a.size == 0 for a in arrays)
                continue
            for got, want in zip(arrays, (pred.depth[~soil], pred.speed[~soil],
                                          pred.depth[soil], pred.speed[soil])):
                np.testing.assert_array_equal(got, want)
