# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""Shared test constants and the bundled parameter file with extra YAML lines."""

from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PARAMS_FILE = REPO / "config" / "params.yaml"


def params_file_with(tmp_path_factory, folder: str, extra: str) -> Path:
    """Write config/params.yaml plus ``extra`` lines to a fresh folder; return the file."""
    path = tmp_path_factory.mktemp(folder) / "params.yaml"
    path.write_text(PARAMS_FILE.read_text() + extra)
    return path
