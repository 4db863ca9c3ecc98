# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 31 item 6: a profile ending in a steep rise is warned about, as a falling one is.

Before, anchor-profile said nothing of a last segment rising 1600 Pa/m to 10 kPa at 10 m,
and anchor-predict's beyond_profile WARNING gave no more than "the strength there is
extrapolated" for a final depth where the extrapolated strength was several times the
last data point's. Now both name the gradient and the factor (EXTRAPOLATION_FACTOR = 2),
as do anchor-plan, anchor-replay's summary and the node's WARN (the shared note).
"""

from anchor_predictor.cli import predict as predict_cli
from anchor_predictor.model import load_parameters, predict
from anchor_predictor.physics.soil.profile import EXTRAPOLATION_FACTOR, steep_tail_note
from anchor_predictor.tracking import Tracker

from ..ags4_files import run
from ..cli_run import run_main
from ..helpers import PARAMS_FILE

T0 = 1_700_000_000_000_000_000


def steep(tmp_path, capsys):
    table = tmp_path / "steep.csv"
    table.write_text("depth (m),strength (kPa)\n0,1\n5,2\n10,10\n")
    fragment = tmp_path / "steep.yaml"
    code, _, err = run(capsys, "--csv", table, "-o", fragment)
    assert code == 0, err
    return fragment, err


def test_anchor_profile_warns_of_a_steep_last_segment(tmp_path, capsys):
    _, err = steep(tmp_path, capsys)
    assert ("WARNING: the last segment rises steeply (1600 Pa/m from 5 to 10 m): below 10 m "
            "the strength continues at that gradient and passes 2 times the last value "
            "(10000 Pa) 6.25 m below it, within 10 m") in err, err
    gentle = tmp_path / "gentle.csv"
    gentle.write_text("depth (m),strength (kPa)\n0,1\n5,2\n10,3\n")
    code, _, err = run(capsys, "--csv", gentle)
    assert code == 0 and "WARNING" not in err, err


def test_predictions_far_down_the_extrapolation_warn_with_the_factor(tmp_path, capsys):
    fragment, _ = steep(tmp_path, capsys)
    files = ["--params-file", PARAMS_FILE, "--params-file", fragment]
    params = load_parameters([PARAMS_FILE, fragment])
    final = predict(params, impact_speed=20.0).final_depth
    there = 10000.0 + 1600.0 * (final - 10.0)
    assert there > EXTRAPOLATION_FACTOR * 10000.0   # the case is what it should be
    done = run_main(predict_cli.main, "anchor-predict", [*files, "--impact-speed", "20"])
    assert done.returncode == 0, done.stderr
    assert (f"the strength there is extrapolated: at {final:.3f} m the strength continued at "
            "the last segment's gradient (1600 Pa/m below 10 m) is "
            f"{there:.6g} Pa, {there / 1e4:.3g} times the last data point's 10000 Pa: more "
            "than 2") in done.stdout, done.stdout
    # Just below the last point the factor is not reached: no such words.
    assert steep_tail_note(params, 12.0) == "" and steep_tail_note(params, 9.0) == ""
    # The node's WARN carries the same words.
    tracker = Tracker(params)
    tracker.speed(T0, -20.0, now_ns=T0)
    tracker.height(T0, 0.0, now_ns=T0)
    _, prediction, error = tracker.run_pending()
    assert error == ""
    status = tracker.status(T0)
    assert status.level == 1 and "times the last data point's 10000 Pa" in status.message
