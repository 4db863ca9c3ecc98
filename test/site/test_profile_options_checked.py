# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
anchor-profile's --density and --water-depth checked by the schema's rules (issue 31, 7).

``--density 1.9`` (the AGS unit Mg/m3 typed as kg/m3), 0, 19 and ``--water-depth -10``
were accepted; 1.9 gave s_u from a near-weightless soil. Now they are refused (rule P3),
and a unit may be written: ``--density 1.9Mg/m3``.
"""

import pytest

from ..ags4_files import run, scpt, write

LOC = {"LOCA_ID": ("", "ID")}


@pytest.fixture
def cpt(tmp_path):
    rows = [["L1", "CPT01", f"{d:.2f}", "", "", f"{q:g}"]
            for d, q in ((0.0, 0.2), (10.0, 0.5), (30.0, 1.0))]
    return write(tmp_path / "s.ags", {"LOCA": (LOC, [["L1"]]), "SCPT": (scpt("MPa"), rows)})


@pytest.mark.parametrize("value,words", [
    ("1.9", "1.9Mg/m3"), ("19", "Mg/m3"), ("0", "> 0"), ("-1900", "> 0"),
    ("nan", "> 0"), ("6000", "<= 5000"), ("1.9 furlongs", "unit"),
    ("0.0019Mg/m3", "1000")])
def test_an_implausible_density_is_refused(cpt, capsys, value, words):
    code, out, err = run(capsys, "--ags4", cpt, "--nkt", 10, "--density", value)
    assert code == 2 and out == "", err
    assert "--density" in err and words in err, err


@pytest.mark.parametrize("value", ["1.9Mg/m3", "1.9 t/m3", "1900 kg/m3", "1.9g/cm3"])
def test_a_density_with_its_unit_is_read_in_it(cpt, capsys, value):
    plain = run(capsys, "--ags4", cpt, "--nkt", 10, "--density", 1900)
    with_unit = run(capsys, "--ags4", cpt, "--nkt", 10, "--density", value)
    assert plain[0] == with_unit[0] == 0, with_unit[2]
    body = [line for line in with_unit[1].splitlines() if not line.startswith("#")]
    assert body == [line for line in plain[1].splitlines() if not line.startswith("#")]


@pytest.mark.parametrize("value", ["-10", "nan", "inf"])
def test_a_negative_water_depth_is_refused(cpt, capsys, value):
    code, _, err = run(capsys, "--ags4", cpt, "--nkt", 10, "--density", 1900,
                       "--water-depth", value)
    assert code == 2 and "--water-depth" in err and ">= 0" in err, err
