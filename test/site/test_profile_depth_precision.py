# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Depths in cm keep their full precision in the fragment (issue 31, item 9).

Converted depths were rounded to 3 decimals (mm), so records 0.2 mm apart (a 2 cm trace
written in cm with 2 decimals is finer) became one depth: "must be strictly increasing
(0 follows 0)". The fragment now writes each depth as the float it is.
"""

from ..ags4_files import arrays, run, scpt, write

LOC = {"LOCA_ID": ("", "ID")}


def test_depths_in_cm_are_written_in_full_precision(tmp_path, capsys):
    rows = [["L1", "CPT01", d, "", "", q] for d, q in
            (("0.00", "0.3"), ("0.02", "0.31"), ("0.04", "0.32"), ("100.02", "0.5"))]
    columns = scpt("MN/m2", extra={"SCPT_DPTH": ("cm", "2DP")})
    path = write(tmp_path / "cm.ags", {"LOCA": (LOC, [["L1"]]), "SCPT": (columns, rows)})
    code, out, err = run(capsys, "--ags4", path, "--nkt", 10, "--density", 1600)
    assert code == 0, err
    assert arrays(out)["soil.profile_depth"] == [0.0, 0.0002, 0.0004, 1.0002]
