# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
``anchor.padeye_offset`` and the final depths of the anchor's top and padeye (issue 17).

Every output is held to an independent computation: the library's final tip depth (and
the rest row of the printed profile) minus ``anchor.length`` or the offset, with the tip
depth itself checked against the reference table of docs/model.md; shallow (negative,
above the mudline) cases included. Outputs: anchor-predict's JSON, CSV and text,
anchor-plan's JSON and text, the replay's CSV and the tracker's diagnostic key values.
"""

from __future__ import annotations

import csv
import json
import re
import subprocess
from pathlib import Path

import pytest
import yaml

from anchor_predictor.cli import plan as plan_cli
from anchor_predictor.cli import predict as predict_cli
from anchor_predictor.cli import replay as replay_cli
from anchor_predictor.model import load_parameters, predict
from anchor_predictor.physics.anchor.embedment import padeye_depth_m, top_depth_m
from anchor_predictor.physics.schema.specs import ParameterError
from anchor_predictor.tracking import Tracker

from ...cli_run import run_main
from ...helpers import PARAMS_FILE, REPO

SAMPLE = REPO / "data" / "sample_installation" / "mcap"
LENGTH = 15.3       # m, the Figure 3 anchor of config/params.yaml
OFFSET = 12.5       # m, a padeye 2.8 m below the tail
# docs/model.md "Reference values": final tip depth at 20 m/s, paper form (0.5 %).
REFERENCE_20 = 40.71
# A clay this strong stops the Figure 3 anchor from 2 m/s with its top above the mudline.
STIFF = {"soil": {"strength_gradient": 40000.0}}


def tool(name: str, *args) -> subprocess.CompletedProcess:
    """Run the console script's main() in this process (test_cli and test_planning run them)."""
    main = {"anchor-predict": predict_cli.main, "anchor-plan": plan_cli.main}[name]
    return run_main(main, name, args)


def params_file(tmp_path: Path, offset: float | None, extra: dict | None = None,
                name: str = "params.yaml") -> Path:
    """Write config/params.yaml with ``anchor.padeye_offset`` (None: not given) and ``extra``."""
    tree = yaml.safe_load(PARAMS_FILE.read_text())
    values = tree["/**"]["ros__parameters"]
    if offset is not None:
        values["anchor"]["padeye_offset"] = offset
    for group, entries in (extra or {}).items():
        values.setdefault(group, {}).update(entries)
    path = tmp_path / name
    path.write_text(yaml.safe_dump(tree))
    return path


# --- the schema -------------------------------------------------------------------------

def test_offset_is_optional_and_bounded_by_the_anchor():
    base = load_parameters(PARAMS_FILE)
    assert base.anchor_padeye_offset == 0.0          # not given
    assert padeye_depth_m(base, 30.0) is None
    at_tail = base.updated({"anchor.padeye_offset": LENGTH})
    assert padeye_depth_m(at_tail, 30.0) == pytest.approx(30.0 - LENGTH, abs=1e-12)
    for bad, words in ((LENGTH + 0.1, "must not exceed anchor.length"),
                       (-1.0, "must be a finite number >= 0")):
        with pytest.raises(ParameterError) as info:
            base.updated({"anchor.padeye_offset": bad})
        message = str(info.value)
        assert message.startswith("anchor.padeye_offset = ") and words in message
        assert "\n" not in message
    # A model input it is not: the prediction is unchanged by it.
    assert (predict(at_tail, impact_speed=10.0).final_depth
            == predict(base, impact_speed=10.0).final_depth)


def test_depths_are_the_tip_depth_less_the_distances_along_the_axis():
    params = load_parameters(PARAMS_FILE).updated({"anchor.padeye_offset": OFFSET})
    for tip in (40.0, 14.0, 3.0, 0.0):
        assert top_depth_m(params, tip) == pytest.approx(tip - LENGTH, abs=1e-12)
        assert padeye_depth_m(params, tip) == pytest.approx(tip - OFFSET, abs=1e-12)
    assert top_depth_m(params, 3.0) < 0 and padeye_depth_m(params, 3.0) < 0


# --- anchor-predict ---------------------------------------------------------------------

def test_predict_json_with_offset(tmp_path):
    proc = tool("anchor-predict", "--params-file", params_file(tmp_path, OFFSET),
                "--impact-speed", 0, 20, "--json")
    assert proc.returncode == 0, proc.stderr
    records = json.loads(proc.stdout)
    library = load_parameters(PARAMS_FILE)
    for record, u0 in zip(records, (0.0, 20.0)):
        final = predict(library, impact_speed=u0).final_depth
        assert record["final_depth_m"] == final
        assert record["top_depth_m"] == pytest.approx(final - LENGTH, abs=1e-9)
        assert record["padeye_depth_m"] == pytest.approx(final - OFFSET, abs=1e-9)
    assert records[1]["final_depth_m"] == pytest.approx(REFERENCE_20, rel=5e-3)
    assert records[1]["top_depth_m"] == pytest.approx(REFERENCE_20 - LENGTH, rel=1e-2)


def test_predict_json_above_the_mudline_is_negative(tmp_path):
    proc = tool("anchor-predict", "--params-file", params_file(tmp_path, OFFSET, STIFF),
                "--impact-speed", 2, "--json")
    assert proc.returncode == 0, proc.stderr
    record = json.loads(proc.stdout)
    final = record["final_depth_m"]
    assert 0 < final < OFFSET < LENGTH     # the case this test is about
    assert record["profile"]["depth_m"][-1] == final
    assert record["top_depth_m"] == pytest.approx(final - LENGTH, abs=1e-9)
    assert record["padeye_depth_m"] == pytest.approx(final - OFFSET, abs=1e-9)
    assert record["top_depth_m"] < record["padeye_depth_m"] < 0


def test_predict_without_offset_prints_no_padeye(tmp_path):
    csv_path = tmp_path / "p.csv"
    proc = tool("anchor-predict", "--impact-speed", 20, "--json", "--csv", csv_path)
    assert proc.returncode == 0, proc.stderr
    record = json.loads(proc.stdout)
    assert record["padeye_depth_m"] is None
    assert record["top_depth_m"] == pytest.approx(record["final_depth_m"] - LENGTH,
                                                  abs=1e-9)
    with open(csv_path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert {row["padeye_depth_m"] for row in rows} == {""}
    text = tool("anchor-predict", "--impact-speed", 20).stdout
    assert "top depth" in text and "padeye" not in text


def test_predict_csv_has_the_rest_rows_depths_on_every_row(tmp_path):
    path = tmp_path / "p.csv"
    proc = tool("anchor-predict", "--params-file", params_file(tmp_path, OFFSET, STIFF),
                "--drop-height", 0, 20, "--csv", path)
    assert proc.returncode == 0, proc.stderr
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    for height in (0.0, 20.0):
        mine = [row for row in rows if float(row["drop_height_m"]) == height]
        rest = float(mine[-1]["depth_m"])          # the profile ends at rest
        assert float(mine[-1]["speed_m_s"]) == 0.0
        assert [float(row["top_depth_m"]) for row in mine] == pytest.approx(
            [rest - LENGTH] * len(mine), abs=1e-9)
        assert [float(row["padeye_depth_m"]) for row in mine] == pytest.approx(
            [rest - OFFSET] * len(mine), abs=1e-9)
    shallow = [row for row in rows if float(row["drop_height_m"]) == 0.0]
    assert float(shallow[0]["top_depth_m"]) < 0 and float(shallow[0]["padeye_depth_m"]) < 0


LINE = re.compile(r"^\s+(final tip|top|padeye) depth\s+(-?\d+\.\d+) m", re.M)


@pytest.mark.parametrize("extra", [None, STIFF], ids=["deep", "shallow"])
def test_predict_text_lines(tmp_path, extra):
    proc = tool("anchor-predict", "--params-file", params_file(tmp_path, OFFSET, extra),
                "--impact-speed", 2)
    assert proc.returncode == 0, proc.stderr
    found = {what: float(value) for what, value in LINE.findall(proc.stdout)}
    assert set(found) == {"final tip", "top", "padeye"}
    library = load_parameters(PARAMS_FILE).updated(
        {f"soil.{k}": v for k, v in (extra or {}).get("soil", {}).items()})
    final = predict(library, impact_speed=2.0).final_depth
    assert found["final tip"] == pytest.approx(final, abs=5e-4)
    assert found["top"] == pytest.approx(final - LENGTH, abs=5e-4)
    assert found["padeye"] == pytest.approx(final - OFFSET, abs=5e-4)


# --- anchor-plan ------------------------------------------------------------------------

QUANTILES = ("p10", "p50", "p90")


def test_plan_json_and_text_deterministic(tmp_path):
    path = params_file(tmp_path, OFFSET)
    proc = tool("anchor-plan", "--params-file", path, "--target-depth", 35, "--json")
    assert proc.returncode == 0, proc.stderr
    plan = json.loads(proc.stdout)
    # The tip depth at the planned height, predicted independently.
    final = predict(load_parameters(path), drop_height=plan["drop_height_m"]).final_depth
    assert plan["final_depth_p50_m"] == pytest.approx(final, abs=1e-9)
    for q in QUANTILES:
        assert plan[f"top_depth_{q}_m"] == pytest.approx(final - LENGTH, abs=1e-9)
        assert plan[f"padeye_depth_{q}_m"] == pytest.approx(final - OFFSET, abs=1e-9)
    text = tool("anchor-plan", "--params-file", path, "--target-depth", 35).stdout
    top = re.search(r"final top depth: (-?\d+\.\d+) m", text)
    padeye = re.search(r"final padeye depth: (-?\d+\.\d+) m", text)
    assert float(top[1]) == pytest.approx(final - LENGTH, abs=5e-3)
    assert float(padeye[1]) == pytest.approx(final - OFFSET, abs=5e-3)


def test_plan_with_a_band_shifts_each_quantile(tmp_path):
    band = {"uncertainty": {"parameters": ["soil.strength_scale"], "cov": [0.3],
                            "samples": 256}}
    path = params_file(tmp_path, OFFSET, band)
    proc = tool("anchor-plan", "--params-file", path, "--target-depth", 35,
                "--confidence", 0.9, "--json")
    assert proc.returncode == 0, proc.stderr
    plan = json.loads(proc.stdout)
    assert plan["final_depth_p10_m"] < plan["final_depth_p90_m"]
    for q in QUANTILES:
        tip = plan[f"final_depth_{q}_m"]
        assert plan[f"top_depth_{q}_m"] == pytest.approx(tip - LENGTH, abs=1e-9)
        assert plan[f"padeye_depth_{q}_m"] == pytest.approx(tip - OFFSET, abs=1e-9)
    text = tool("anchor-plan", "--params-file", path, "--target-depth", 35,
                "--confidence", 0.9).stdout
    line = next(ln for ln in text.splitlines() if ln.startswith("final padeye depth"))
    printed = [float(v) for v in re.findall(r"P\d0 (-?\d+\.\d+) m", line)]
    assert printed == [pytest.approx(plan[f"final_depth_{q}_m"] - OFFSET, abs=5e-3)
                       for q in QUANTILES]


def test_plan_without_offset_has_no_padeye(tmp_path):
    proc = tool("anchor-plan", "--target-depth", 35, "--json")
    assert proc.returncode == 0, proc.stderr
    plan = json.loads(proc.stdout)
    assert [plan[f"padeye_depth_{q}_m"] for q in QUANTILES] == [None] * 3
    assert plan["top_depth_p50_m"] == pytest.approx(plan["final_depth_p50_m"] - LENGTH,
                                                    abs=1e-9)
    assert "padeye" not in tool("anchor-plan", "--target-depth", 35).stdout


# --- the replay's CSV and the tracker's key values ---------------------------------------

def test_replay_csv_rows(tmp_path, capsys):
    path = params_file(tmp_path, OFFSET)
    out = tmp_path / "r.csv"
    assert replay_cli.main([str(SAMPLE), "--params-file", str(path), "--csv", str(out)]) == 0
    capsys.readouterr()
    with open(out, newline="") as handle:
        rows = list(csv.DictReader(handle))
    predicted = [row for row in rows if row["final_depth_m"]]
    assert len(predicted) > 100   # the final depths themselves: replay/test_offline.py
    for row in predicted:
        final = float(row["final_depth_m"])
        assert float(row["top_depth_m"]) == pytest.approx(final - LENGTH, abs=1e-9)
        assert float(row["padeye_depth_m"]) == pytest.approx(final - OFFSET, abs=1e-9)
    assert all(row["top_depth_m"] == row["padeye_depth_m"] == "" for row in rows
               if not row["final_depth_m"])


T0 = 1_700_000_000_000_000_000


@pytest.mark.parametrize("offset", [OFFSET, None], ids=["offset", "no offset"])
def test_tracker_key_values(offset):
    params = load_parameters(PARAMS_FILE).updated(
        {"soil.strength_gradient": 40000.0, "anchor.padeye_offset": offset or 0.0})
    tracker = Tracker(params)
    values = dict(tracker.status(T0).values)
    assert values["top_depth (m)"] == values["padeye_depth (m)"] == ""
    tracker.speed(T0, -2.0, now_ns=T0)
    tracker.height(T0, 0.5, now_ns=T0)
    _, prediction, error = tracker.run_pending()
    assert error == ""
    final = predict(params, drop_height=0.5, speed=2.0).final_depth
    assert prediction.final_depth == final and final < OFFSET
    values = dict(tracker.status(T0).values)
    assert float(values["top_depth (m)"]) == pytest.approx(final - LENGTH, abs=1e-4)
    assert float(values["top_depth (m)"]) < 0
    if offset is None:
        assert values["padeye_depth (m)"] == ""
    else:
        padeye = float(values["padeye_depth (m)"])
        assert padeye == pytest.approx(final - OFFSET, abs=1e-4) and padeye < 0
