# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
``anchor-replay``: the predictor over rosbag2 recordings, offline or live.

Offline in :mod:`.offline` (written by :mod:`.output_bag`, reported by :mod:`.report`,
measured speed after impact in :mod:`.soil_series`), live in
:mod:`anchor_predictor.ros.bag_player`; the command line in
:mod:`anchor_predictor.cli.replay`. The names below are the package's public interface.
"""

from anchor_predictor.tracking import load_config

from .offline import INPUT_KINDS, Problem, Record, ReplayError, ReplayRun, parse_remaps, replay
from .output_bag import (OUTPUT_QOS, OUTPUT_TYPES, OutputBag, diagnostics_cdr, float64_cdr,
                         path_cdr, profile_cdr)
from .report import PREDICTION_COLUMNS, print_summary, write_csv
from .soil_series import MeasuredSoil, SoilSeries, measured_soil, soil_series

__all__ = ["INPUT_KINDS", "MeasuredSoil", "OUTPUT_QOS", "OUTPUT_TYPES", "OutputBag",
           "PREDICTION_COLUMNS", "Problem", "Record", "ReplayError", "ReplayRun", "SoilSeries",
           "diagnostics_cdr", "float64_cdr", "load_config", "measured_soil",
           "parse_remaps", "path_cdr", "print_summary", "profile_cdr", "replay",
           "soil_series", "write_csv"]
