# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
``anchor-profile``: CSV and AGS4 site data to a site-profile fragment.

Run as a user runs it; the AGS4 files are written by python-ags4 itself.
"""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from anchor_predictor.cli import profile as profile_cli
from anchor_predictor.model import load_parameters, predict
from anchor_predictor.parameter_files import parameters_from_yaml_text
from anchor_predictor.physics.schema.parameters import make_parameters
from anchor_predictor.site.simplify import simplify

from ..cli_run import run_main
from ..helpers import PARAMS_FILE, REPO

SCRIPT = Path(sys.executable).parent / "anchor-profile"
COMMAND = ([str(SCRIPT)] if SCRIPT.exists()
           else [sys.executable, "-m", "anchor_predictor.cli.profile"])


def run(*args, script=False):
    """Run anchor-profile: main() in this process, or the console script (``script``)."""
    if not script:
        return run_main(profile_cli.main, "anchor-profile", args)
    return subprocess.run(COMMAND + [str(a) for a in args], capture_output=True, text=True,
                          timeout=120, cwd=REPO)


def soil_of(text):
    flat = parameters_from_yaml_text(text)
    return {k: v for k, v in flat.items()}


def write_ags4(path, scpt_rows, extra=None, bden=True):
    """Write an AGS4 file with PROJ, LOCA, SCPG and SCPT groups, by python-ags4."""
    import pandas as pd  # here: a second to import, and every xdist worker collects this
    from python_ags4 import AGS4

    def group(headings, units, types, rows):
        cols = ["HEADING"] + headings
        data = [dict(zip(cols, ["UNIT"] + units)), dict(zip(cols, ["TYPE"] + types))]
        data += [dict(zip(cols, ["DATA"] + [str(v) for v in r])) for r in rows]
        return pd.DataFrame(data, columns=cols)

    heads = ["LOCA_ID", "SCPG_TESN", "SCPT_DPTH", "SCPT_QT"] + (["SCPT_BDEN"] if bden else [])
    units = ["", "", "m", "MPa"] + (["Mg/m3"] if bden else [])
    types = ["ID", "X", "2DP", "4DP"] + (["2DP"] if bden else [])
    tables = {
        "PROJ": group(["PROJ_ID", "PROJ_NAME"], ["", ""], ["ID", "X"], [["P1", "test"]]),
        "LOCA": group(["LOCA_ID"], [""], ["ID"], [["CPT01"]]),
        "SCPG": group(["LOCA_ID", "SCPG_TESN"], ["", ""], ["ID", "X"], [["CPT01", "1"]]),
        "SCPT": group(heads, units, types, scpt_rows),
    }
    tables.update(extra or {})
    AGS4.dataframe_to_AGS4(tables, {}, str(path), warnings=False)
    # The round trip through python-ags4's own reader is what anchor-profile uses.
    read, _ = AGS4.AGS4_to_dataframe(str(path))
    assert set(tables) <= set(read)
    return path


def test_small_cpt_case_is_hand_checked(tmp_path):
    """
    Check a small CPT case against s_u computed by hand.

    q_t 0.112 .. 0.142 MPa at 0.5 .. 2 m, bulk density 1.6 Mg/m3, N_kt = 15:
    sigma_v0 = 9.81 x 1600 x d = 15696 d Pa, s_u = (q_t - sigma_v0) / 15:
    0.5 m: (112000 - 7848) / 15 = 6943.47; 1.0 m: (122000 - 15696) / 15 = 7086.93;
    1.5 m: (132000 - 23544) / 15 = 7230.40; 2.0 m: (142000 - 31392) / 15 = 7373.87 Pa.
    """
    rows = [["CPT01", "1", f"{d:.2f}", f"{q:.4f}", "1.60"]
            for d, q in ((0.5, 0.112), (1.0, 0.122), (1.5, 0.132), (2.0, 0.142))]
    path = write_ags4(tmp_path / "site.ags", rows)
    proc = run("--ags4", path, "--top", "carry", "--nkt", 15)
    assert proc.returncode == 0, proc.stderr
    flat = soil_of(proc.stdout)
    assert flat["soil.profile_depth"] == [0.0, 0.5, 1.0, 1.5, 2.0]
    assert flat["soil.profile_strength"] == [6943.5, 6943.5, 7086.9, 7230.4, 7373.9]
    assert flat["soil.profile_density"] == [1600.0] * 5
    assert "N_kt = 15" in proc.stdout and "carried up to the mudline" in proc.stdout
    # The fragment is a valid parameter set together with the anchor and the clay.
    base = load_parameters(PARAMS_FILE).as_dict()
    params = make_parameters({**base, **flat})
    assert predict(params, impact_speed=10.0).beyond_profile


def test_dense_cpt_trace_is_simplified_within_the_stated_error(tmp_path):
    """Check that a 2 cm CPT trace of a three-segment truth plus noise gives 8 points."""
    rng = np.random.default_rng(7)
    depth = np.round(np.arange(0.02, 30.0, 0.02), 2)
    truth_qt = np.interp(depth, [0, 3, 4, 30], [0.05, 0.12, 0.45, 1.2])  # MPa
    noisy = truth_qt + rng.normal(0, 0.002, depth.size)
    rows = [["CPT01", "1", f"{d:.2f}", f"{q:.4f}"] for d, q in zip(depth, noisy)]
    path = write_ags4(tmp_path / "dense.ags", rows, bden=False)
    # 8 points hold the strength integral within 1.45 % over 0-1 m: rule P2's 1 % relaxed.
    proc = run("--ags4", path, "--top", "carry", "--nkt", 14, "--density", 1700,
               "--max-points", 8, "--integral-tolerance", 2)
    assert proc.returncode == 0, proc.stderr
    flat = soil_of(proc.stdout)
    kept_d, kept_s = flat["soil.profile_depth"], flat["soil.profile_strength"]
    assert len(kept_d) == 8 and "soil.profile_density" not in flat
    # Independent recomputation of the data series and of the deviation.
    q_pa = np.round(noisy, 4) * 1e6
    sigma = 9.81 * 1700 * depth
    s_u = np.concatenate(([(q_pa[0] - sigma[0]) / 14], (q_pa - sigma) / 14))
    d_all = np.concatenate(([0.0], depth))
    err = np.max(np.abs(s_u - np.interp(d_all, kept_d, kept_s)))
    stated = float(proc.stdout.split("largest deviation from the data ")[1].split()[0])
    assert err == pytest.approx(stated, rel=1e-3, abs=0.2)
    # The kinks of the truth are found: 8 points within a few noise levels of it.
    assert min(abs(d - 3.0) for d in kept_d) < 0.2 and min(abs(d - 4.0) for d in kept_d) < 0.2
    assert err < 6 * 2000.0 / 14


def test_simplify_recovers_an_exact_polyline_and_respects_the_tolerance():
    x = np.linspace(0.0, 10.0, 1001)
    y = np.interp(x, [0, 2, 5, 10], [0.0, 4.0, -1.0, 3.0])
    result = simplify(x, y, max_points=10, tolerance=1e-9)
    assert x[result.indices].tolist() == [0.0, 2.0, 5.0, 10.0]
    assert result.max_error < 1e-12
    coarse = simplify(x, y, max_points=3)
    assert len(coarse.indices) == 3 and coarse.max_error > 0.5
    assert coarse.max_error == pytest.approx(
        np.max(np.abs(y - np.interp(x, x[coarse.indices], y[coarse.indices]))))


def test_csv_with_units_in_the_header(tmp_path):
    path = tmp_path / "site.csv"
    path.write_text("depth (m),s_u [kPa],unit_weight_kN_m3,remark\n"
                    "0,2.0,15.696,crust\n4,6.0,16.677,crust\n10,30,17.658,clay\n")
    proc = run("--csv", path, script=True)      # the console script itself
    assert proc.returncode == 0, proc.stderr
    flat = soil_of(proc.stdout)
    assert flat["soil.profile_depth"] == [0.0, 4.0, 10.0]
    assert flat["soil.profile_strength"] == [2000.0, 6000.0, 30000.0]
    # gamma / g: 15.696 kN/m3 / 9.81 = 1600 kg/m3
    assert flat["soil.profile_density"] == [1600.0, 1700.0, 1800.0]


@pytest.mark.parametrize("text,args,message", [
    ("depth,strength (kPa)\n0,1\n", (), "CSV column 1 'depth': no unit in the header"),
    ("depth (ft),strength (kPa)\n0,1\n", (), "unit 'ft' not one of m, cm"),
    ("depth (m),strength (kPa)\n0,1\n5,x\n", (), "line 3: strength 'x' is not a number"),
    ("depth (m),strength (kPa)\n0,1\n5,-2\n", (),
     "soil.profile_strength[1] = -2000.0: each value must be a finite number >= 0"),
    ("depth (m),colour (rgb)\n0,1\n", (), "no strength column"),
])
def test_bad_csv_is_a_one_line_error_exit_2(tmp_path, text, args, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    proc = run("--csv", path, *args)
    assert proc.returncode == 2 and proc.stdout == ""
    assert len(proc.stderr.splitlines()) == 1 and message in proc.stderr, proc.stderr


def test_cpt_without_nkt_or_density_is_refused(tmp_path):
    rows = [["CPT01", "1", "1.00", "0.1200"]]
    path = write_ags4(tmp_path / "s.ags", rows, bden=False)
    no_nkt = run("--ags4", path)
    assert no_nkt.returncode == 2 and "--nkt is required" in no_nkt.stderr
    no_rho = run("--ags4", path, "--nkt", 15)
    assert no_rho.returncode == 2 and "give the soil's bulk density with --density" \
        in no_rho.stderr


def test_direct_strength_records_from_vane_and_triaxial(tmp_path):
    import pandas as pd
    from python_ags4 import AGS4  # noqa: F401  (written through write_ags4)

    def group(headings, units, types, rows):
        cols = ["HEADING"] + headings
        data = [dict(zip(cols, ["UNIT"] + units)), dict(zip(cols, ["TYPE"] + types))]
        data += [dict(zip(cols, ["DATA"] + [str(v) for v in r])) for r in rows]
        return pd.DataFrame(data, columns=cols)

    extra = {
        "IVAN": group(["LOCA_ID", "IVAN_DPTH", "IVAN_TESN", "IVAN_IVAN"], ["", "m", "", "kPa"],
                      ["ID", "2DP", "X", "XN"],
                      [["CPT01", "1.00", "1", "5"], ["CPT01", "6.00", "2", "20"]]),
        "TRIT": group(["LOCA_ID", "SAMP_TOP", "SPEC_DPTH", "TRIT_CU"], ["", "m", "m", "kPa"],
                      ["ID", "2DP", "2DP", "0DP"],
                      [["CPT01", "6.00", "6.00", "24"], ["CPT01", "12.00", "12.00", "40"]]),
    }
    path = write_ags4(tmp_path / "lab.ags", [["CPT01", "1", "1.00", "0.1200", "1.60"]], extra)
    proc = run("--ags4", path, "--top", "carry", "--direct")
    assert proc.returncode == 0, proc.stderr
    flat = soil_of(proc.stdout)
    assert flat["soil.profile_depth"] == [0.0, 1.0, 6.0, 12.0]
    # 6 m: vane 20 and triaxial 24 kPa -> their mean.
    assert flat["soil.profile_strength"] == [5000.0, 5000.0, 22000.0, 40000.0]
