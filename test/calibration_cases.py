# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""The truth and tables of the calibration tests (calibration/test_library.py, its CLI file)."""

from .helpers import REPO

FIELD = REPO / "data" / "synthetic_field"
# The truth of the tests: tens of percent off the site file (1, 0.2, 0.4, 0.7).
TRUTH = {"soil.strength_scale": 1.3, "soil.rate_parameter": 0.15,
         "soil.adhesion_factor": 0.3, "anchor.drag_coefficient": 0.9}
TABLE_FIT = ["soil.strength_scale", "soil.adhesion_factor"]
HEIGHTS = (5.0, 10.0, 20.0, 40.0, 80.0, 160.0, 320.0)


def write_table(path, rows, start="drop_height_m"):
    """Write a --table of (start, final depth) rows at ``path``; return the path."""
    path.write_text(f"name,{start},final_depth_m\n" + "".join(
        f"d{i},{s:g},{d!r}\n" for i, (s, d) in enumerate(rows)), encoding="utf-8")
    return path
