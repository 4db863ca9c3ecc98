# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Soil that was never measured (data starting below the mudline): refused, or --top's rule.

Issue 31, item 3: a CPT starting at 10 m had its first record carried up to the mudline,
said only in a comment. Now anchor-profile refuses such data unless --top says how to
fill the range (docs/site_profiles.md, rule P1), and then warns on stderr and names the
range in the fragment's header.
"""

import pytest

from ..ags4_files import arrays, header, run

TABLE = "depth (m),strength (kPa)\n10,8\n20,23\n30,38\n"


@pytest.fixture
def late(tmp_path):
    path = tmp_path / "late.csv"
    path.write_text(TABLE)
    return path


def test_data_starting_below_the_mudline_are_refused_without_top(late, capsys):
    code, out, err = run(capsys, "--csv", late)
    assert code == 2, (out, err)
    assert out == ""
    assert "0-10 m" in err and "--top" in err and "unmeasured" in err, err


@pytest.mark.parametrize("top,mudline", [("carry", 8000.0), ("2000", 2000.0),
                                         ("2kPa", 2000.0), ("500/m", 3000.0),
                                         ("5000/m", 0.0)])
def test_top_fills_the_range_by_its_rule_with_a_warning(late, capsys, top, mudline):
    code, out, err = run(capsys, "--csv", late, "--top", top)
    assert code == 0, err
    flat = arrays(out)
    assert flat["soil.profile_depth"] == [0.0, 10.0, 20.0, 30.0]
    assert flat["soil.profile_strength"] == [mudline, 8000.0, 23000.0, 38000.0]
    warned = [line for line in err.splitlines() if "WARNING" in line]
    assert len(warned) == 1 and "0-10 m" in warned[0] and "not measured" in warned[0], err
    assert f"--top {top}" in warned[0]
    assert "0-10 m" in header(out) and "not measured" in header(out)


@pytest.mark.parametrize("top", ["", "x", "-5", "nan", "3/s", "inf"])
def test_a_bad_top_is_a_usage_error(late, capsys, top):
    code, _, err = run(capsys, "--csv", late, "--top", top)
    assert code == 2
    assert "--top" in err


def test_top_is_refused_for_data_measured_from_the_mudline(tmp_path, capsys):
    path = tmp_path / "full.csv"
    path.write_text("depth (m),strength (kPa)\n0,1\n10,8\n")
    code, _, err = run(capsys, "--csv", path, "--top", "carry")
    assert code == 2 and "--top" in err and "from the mudline" in err, err
