# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
``--params-file`` given twice in every tool: the files overlay, a later one winning.

The node merges its ``--params-file`` arguments so (rcl; test_parameter_files_rcl checks
the rule against rclpy); a site profile fragment from anchor-profile goes after the
site's file instead of being merged by hand (issue 31, item 2). Each tool on the two
files must give what it gives on the hand-merged file, and not what the first alone gives.
"""

import json

import pytest
import yaml

from anchor_predictor.cli import calibrate as calibrate_cli
from anchor_predictor.cli import plan as plan_cli
from anchor_predictor.cli import predict as predict_cli
from anchor_predictor.cli import profile as profile_cli
from anchor_predictor.cli import replay as replay_cli
from anchor_predictor.model import load_parameters, predict

from ..cli_run import run_main
from ..helpers import PARAMS_FILE, REPO

SAMPLE_BAG = REPO / "data" / "sample_installation" / "mcap"


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """Return the bundled file, a fragment from anchor-profile, the two merged by hand."""
    tmp = tmp_path_factory.mktemp("overlay")
    table = tmp / "site.csv"
    table.write_text("depth (m),strength (kPa)\n0,4\n10,20\n40,80\n")
    fragment = tmp / "profile.yaml"
    done = run_main(profile_cli.main, "anchor-profile", ["--csv", table, "-o", fragment])
    assert done.returncode == 0, done.stderr
    # By hand: the fragment's values in a later section that applies to the node.
    merged = tmp / "merged.yaml"
    merged.write_text(PARAMS_FILE.read_text() + fragment.read_text().replace(
        "/**:", "/**/anchor_predictor:"))
    assert load_parameters(merged).soil_profile_depth == (0.0, 10.0, 40.0)
    drops = tmp / "drops.csv"
    truth = load_parameters(merged).updated({"soil.strength_scale": 1.2})
    drops.write_text("impact_speed_m_s,final_depth_m\n" + "".join(
        f"{u},{predict(truth, impact_speed=u).final_depth}\n" for u in (8.0, 16.0, 24.0)))
    return {"tmp": tmp, "fragment": fragment, "merged": merged, "drops": drops}


def overlay(files):
    return ["--params-file", PARAMS_FILE, "--params-file", files["fragment"]]


def test_the_loader_overlays_files_in_order(files):
    both = load_parameters([PARAMS_FILE, files["fragment"]])
    assert both == load_parameters(files["merged"])
    assert both != load_parameters(PARAMS_FILE)


def test_anchor_predict_overlays_its_params_files(files):
    args = ["--impact-speed", "12", "--json"]
    got = run_main(predict_cli.main, "anchor-predict", overlay(files) + args)
    assert got.returncode == 0, got.stderr
    by_hand = run_main(predict_cli.main, "anchor-predict",
                       ["--params-file", files["merged"]] + args)
    first = run_main(predict_cli.main, "anchor-predict", ["--params-file", PARAMS_FILE] + args)
    depth = json.loads(got.stdout)["final_depth_m"]
    assert depth == json.loads(by_hand.stdout)["final_depth_m"]
    assert depth != json.loads(first.stdout)["final_depth_m"]


def test_anchor_plan_overlays_its_params_files(files):
    args = ["--target-depth", "40", "--json"]
    got = run_main(plan_cli.main, "anchor-plan", overlay(files) + args)
    assert got.returncode == 0, got.stderr
    by_hand = run_main(plan_cli.main, "anchor-plan", ["--params-file", files["merged"]] + args)
    first = run_main(plan_cli.main, "anchor-plan", ["--params-file", PARAMS_FILE] + args)
    height = json.loads(got.stdout)["drop_height_m"]
    assert height == json.loads(by_hand.stdout)["drop_height_m"]
    assert height != json.loads(first.stdout)["drop_height_m"]


def test_anchor_calibrate_overlays_its_params_files_and_writes_them_merged(files):
    out = files["tmp"] / "calibrated.yaml"
    args = ["--fit", "soil.strength_scale", "--table", files["drops"], "--json",
            "--model-error", "0"]
    got = run_main(calibrate_cli.main, "anchor-calibrate", overlay(files) + args
                   + ["--out", out])
    assert got.returncode == 0, got.stderr
    by_hand = run_main(calibrate_cli.main, "anchor-calibrate",
                       ["--params-file", files["merged"]] + args)
    fitted = json.loads(got.stdout)
    assert fitted == json.loads(by_hand.stdout)
    scale = load_parameters(out).soil_strength_scale
    assert scale == pytest.approx(1.2, rel=1e-3)
    # The written file alone gives what the two files gave, with the fit.
    assert load_parameters(out) == load_parameters(files["merged"]).updated(
        {"soil.strength_scale": scale, **{
            n: v for n, v in load_parameters(out).as_dict().items()
            if n.startswith(("uncertainty.", "calibration."))}})
    assert "+ " + str(files["fragment"]) in out.read_text().splitlines()[0]
    yaml.safe_load(out.read_text())


def test_anchor_replay_overlays_its_params_files(files):
    csv_overlay, csv_hand, csv_first = (files["tmp"] / f"{n}.csv"
                                        for n in ("overlay", "hand", "first"))
    got = run_main(replay_cli.main, "anchor-replay",
                   [SAMPLE_BAG, "--csv", csv_overlay] + overlay(files))
    assert got.returncode == 0, got.stderr
    assert f"{PARAMS_FILE} + {files['fragment']}" in got.stdout
    for csv, params_file in ((csv_hand, files["merged"]), (csv_first, PARAMS_FILE)):
        done = run_main(replay_cli.main, "anchor-replay",
                        [SAMPLE_BAG, "--csv", csv, "--params-file", params_file])
        assert done.returncode == 0, done.stderr
    assert csv_overlay.read_text() == csv_hand.read_text()
    assert csv_overlay.read_text() != csv_first.read_text()


def test_a_file_in_the_overlay_for_no_section_of_the_node_is_refused(files):
    other = files["tmp"] / "other.yaml"
    other.write_text("other_node:\n  ros__parameters: {x: 1}\n")
    got = run_main(predict_cli.main, "anchor-predict",
                   ["--params-file", PARAMS_FILE, "--params-file", other,
                    "--impact-speed", "10"])
    assert got.returncode == 2
    assert f"{other}: no section for node '/anchor_predictor'" in got.stderr
