# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""Shared test constants and the bundled parameter file with extra YAML lines."""

from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PARAMS_FILE = REPO / "config" / "params.yaml"


def params_file_with(tmp_path_factory, folder: str, extra: str,
                     base: Path = PARAMS_FILE) -> Path:
    """Write ``base`` (config/params.yaml) plus ``extra`` lines to a fresh folder; return it."""
    path = tmp_path_factory.mktemp(folder) / base.name
    path.write_text(base.read_text() + extra)
    return path
