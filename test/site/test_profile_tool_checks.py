# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
``anchor-profile`` on the CSV files users write, its warnings, and the profile summary.

Semicolon and tab CSV (with a decimal comma), a header typo answered with the headers
found, a falling last segment warned about, and anchor-predict's summary giving the
profile's strength range.
"""

import pytest

from ..ags4_files import arrays, header, run
from ..helpers import REPO
from ..cli.test_predict import run as run_predict

LAYERED = REPO / "config" / "scenarios" / "layered_site.yaml"


@pytest.mark.parametrize("text,name", [
    ("depth (m);s_u (kPa);density (t/m3)\n0;2,5;1,6\n4;6,0;1,7\n", "semicolon"),
    ("depth (m)\ts_u (kPa)\tdensity (t/m3)\n0\t2.5\t1.6\n4\t6\t1.7\n", "tab"),
])
def test_csv_delimiter_is_detected_and_said(tmp_path, capsys, text, name):
    path = tmp_path / "site.csv"
    path.write_text(text)
    code, out, err = run(capsys, "--csv", path)
    assert code == 0, err
    flat = arrays(out)
    assert flat["soil.profile_depth"] == [0.0, 4.0]
    assert flat["soil.profile_strength"] == [2500.0, 6000.0]
    assert flat["soil.profile_density"] == [1600.0, 1700.0]
    assert f"CSV delimiter: {name}" in header(out)


def test_a_header_typo_echoes_the_headers_found(tmp_path, capsys):
    path = tmp_path / "typo.csv"
    path.write_text("dpeth (m),strength (kPa)\n0,1\n")
    code, out, err = run(capsys, "--csv", path)
    assert code == 2 and len(err.splitlines()) == 1
    assert "no depth column (header names: depth, with a unit); the header has " \
           "'dpeth (m)', 'strength (kPa)'" in err, err


@pytest.mark.parametrize("last,warned", [(15.0, True), (20.0, False), (25.0, False)])
def test_a_falling_last_segment_is_warned_about(tmp_path, capsys, last, warned):
    path = tmp_path / "vane.csv"
    path.write_text(f"depth (m),s_u (kPa)\n0,10\n5,20\n10,{last}\n")
    code, out, err = run(capsys, "--csv", path)
    assert code == 0, err
    lines = [line for line in err.splitlines() if "WARNING" in line]
    assert len(lines) == warned
    if warned:
        assert ("the last segment falls (s_u 20000 Pa at 5 m to 15000 Pa at 10 m): below "
                "10 m the strength is not data but the model's extrapolation") in lines[0]
        assert "# WARNING: the last segment falls" in out


def test_predict_summary_gives_the_profile_strength_range(tmp_path):
    path = tmp_path / "site.yaml"
    path.write_text(LAYERED.read_text().replace(
        "profile_strength: [1000.0, 6000.0, 20000.0, 30000.0, 50000.0]",
        "profile_strength: [3000.0, 1000.0, 60000.0, 30000.0, 50000.0]"))
    proc = run_predict("--params-file", path, "--impact-speed", 5)
    assert proc.returncode == 0, proc.stderr
    assert ("site profile of 5 points to 30 m (s_u 3000 Pa at the top, 50000 Pa at 30 m, "
            "min 1000, max 60000)") in proc.stdout


def test_cpt_options_are_refused_with_a_csv(tmp_path, capsys):
    path = tmp_path / "site.csv"
    path.write_text("depth (m),s_u (kPa)\n0,1\n5,2\n")
    code, out, err = run(capsys, "--csv", path, "--density", 1600)
    assert code == 2 and out == ""
    assert "--density and --water-depth go with --ags4 CPT data" in err
