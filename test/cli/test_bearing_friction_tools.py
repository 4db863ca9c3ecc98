# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
``model.kind: bearing_friction`` everywhere: the tools, the node's decisions, the replay.

Each runs as a user runs it (the CLIs' main() in this process, cli_run.py) on a parameter
file that selects the model, and gives the library's answer under that model, which
differs from the paper model's.
"""

import json

import pytest

from anchor_predictor import replay
from anchor_predictor.calibration.fit import fit
from anchor_predictor.calibration.records import read_table
from anchor_predictor.calibration.synthetic import table_records
from anchor_predictor.cli import calibrate as calibrate_cli
from anchor_predictor.cli import plan as plan_cli
from anchor_predictor.model import load_parameters, plan_drop, predict, predict_band
from anchor_predictor.tracking import InputRejected, Settings, Tracker
from anchor_predictor.tracking.parameter_updates import updated

from ..cli_run import run_main
from ..helpers import PARAMS_FILE, REPO
from .test_predict import run as run_predict

SAMPLE = REPO / "data" / "sample_installation"
KIND = "      traction_integral: paper"


@pytest.fixture(scope="module")
def bf_file(tmp_path_factory):
    """config/params.yaml with model.kind: bearing_friction (and N_c, C_d stated)."""
    text = PARAMS_FILE.read_text()
    assert KIND in text
    path = tmp_path_factory.mktemp("bf") / "params.yaml"
    path.write_text(text.replace(KIND, KIND + "\n      kind: bearing_friction\n"
                                 "      tip_bearing_factor: 12.0\n"
                                 "      soil_drag_coefficient: 0.24"))
    return path


@pytest.fixture(scope="module")
def bf(bf_file):
    return load_parameters(bf_file)


@pytest.fixture(scope="module")
def paper():
    return load_parameters(PARAMS_FILE)


def test_the_file_selects_the_model(bf, paper):
    assert (bf.model_kind, paper.model_kind) == ("bearing_friction", "sharma2019")
    assert bf == paper.updated({"model.kind": "bearing_friction"})


def test_anchor_predict_gives_the_models_depth(bf_file, bf, paper):
    proc = run_predict("--params-file", bf_file, "--impact-speed", 20, "--json")
    assert proc.returncode == 0, proc.stderr
    record = json.loads(proc.stdout)
    assert record["final_depth_m"] == predict(bf, impact_speed=20.0).final_depth
    assert record["final_depth_m"] != pytest.approx(
        predict(paper, impact_speed=20.0).final_depth, rel=0.05)
    text = run_predict("--params-file", bf_file, "--impact-speed", 20).stdout
    assert "model: bearing_friction" in text
    # The force columns are the model's own (issue 31), not the paper's normal/shear.
    header = next(line for line in text.splitlines() if "time s" in line)
    assert "bearing kN" in header and "friction kN" in header and "normal" not in header
    assert "bearing: tip (and fin) bearing + soil drag + buoyancy, friction: shaft" in text


def test_anchor_predict_band_is_the_models_band(bf_file, bf):
    vary = ["--vary", "soil.strength_scale=0.2", "--vary", "model.tip_bearing_factor=0.2"]
    proc = run_predict("--params-file", bf_file, "--drop-height", 20, "--band", *vary,
                       "--json")
    assert proc.returncode == 0, proc.stderr
    band = json.loads(proc.stdout)["band"]
    expected = predict_band(bf.updated({
        "uncertainty.parameters": ["soil.strength_scale", "model.tip_bearing_factor"],
        "uncertainty.cov": [0.2, 0.2]}), drop_height=20.0)
    assert band["final_depth_m"]["p50"] == expected.final_depth_p50
    assert {row["parameter"] for row in band["tornado"]} == {"soil.strength_scale",
                                                             "model.tip_bearing_factor"}


def test_anchor_plan_plans_with_the_model(bf_file, bf, paper):
    proc = run_main(plan_cli.main, "anchor-plan", ["--params-file", str(bf_file),
                                                   "--target-depth", "34", "--json"])
    assert proc.returncode == 0, proc.stderr
    record = json.loads(proc.stdout)
    plan = plan_drop(bf, 34.0)
    assert record["drop_height_m"] == pytest.approx(plan.drop_height)
    # Forward: the planned height reaches the target under this model.
    assert predict(bf, drop_height=plan.drop_height).final_depth == pytest.approx(34.0,
                                                                                  abs=0.01)
    assert plan.drop_height != pytest.approx(plan_drop(paper, 34.0).drop_height, rel=0.05)


def test_anchor_calibrate_fits_under_the_model(bf_file, bf, paper, tmp_path):
    truth = bf.updated({"soil.strength_scale": 1.3})
    records, _ = table_records(truth, (5.0, 20.0, 80.0, 320.0), seed=3, depth_noise=0.0)
    table = tmp_path / "drops.csv"
    table.write_text("name,drop_height_m,final_depth_m\n" + "".join(
        f"d{i},{r.drop_height:g},{r.final_depth!r}\n" for i, r in enumerate(records)))
    proc = run_main(calibrate_cli.main, "anchor-calibrate", [
        "--params-file", str(bf_file), "--fit", "soil.strength_scale", "--table", str(table),
        "--json", "--model-error", "0"])
    assert proc.returncode == 0, proc.stderr
    fitted = json.loads(proc.stdout)["fitted"]["soil.strength_scale"]
    assert fitted == pytest.approx(1.3, rel=1e-3)
    # The paper's model explains the same drops with another strength.
    under_paper = fit(paper, read_table(table), ["soil.strength_scale"])
    assert under_paper.fitted["soil.strength_scale"] != pytest.approx(1.3, rel=0.05)


def test_the_nodes_parameter_interface_switches_the_model(paper):
    """A parameter change of model.kind (as ros2 param set sends it) re-predicts with it."""
    tracker = Tracker(paper, Settings(input_timeout=2.0, max_skew=0.05))
    changed, _ = updated(paper, Settings(), {"model.kind": "bearing_friction",
                                             "model.tip_bearing_factor": 10.0})
    assert (changed.model_kind, changed.model_tip_bearing_factor) == ("bearing_friction",
                                                                      10.0)
    t0 = 1_700_000_000_000_000_000
    tracker.speed(t0, -6.0, now_ns=t0)
    tracker.height(t0, 18.0, now_ns=t0)
    _, first, _ = tracker.run_pending()
    assert first.final_depth == predict(paper, drop_height=18.0, speed=6.0).final_depth
    assert tracker.apply(changed, now_ns=t0)
    _, second, error = tracker.run_pending()
    assert error == ""
    assert second.final_depth == predict(changed, drop_height=18.0, speed=6.0).final_depth
    with pytest.raises(InputRejected, match="model.kind = 'hydro'"):
        updated(paper, Settings(), {"model.kind": "hydro"})


def test_replay_predicts_with_the_model(bf_file, bf):
    loaded, settings, _ = replay.load_config(bf_file)
    assert loaded == bf
    run = replay.replay(SAMPLE / "mcap", loaded, settings)
    in_water = [r for r in run.records if r.request.drop_height is not None]
    record = in_water[len(in_water) // 2]
    request = record.request
    assert request.params.model_kind == "bearing_friction"
    expected = predict(request.params, drop_height=request.drop_height, speed=request.speed)
    assert record.prediction.final_depth == expected.final_depth
    paper = request.params.updated({"model.kind": "sharma2019"})
    assert expected.final_depth != pytest.approx(
        predict(paper, drop_height=request.drop_height, speed=request.speed).final_depth,
        rel=0.05)
