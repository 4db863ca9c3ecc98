"""Shared test constants."""

from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PARAMS_FILE = REPO / "config" / "params.yaml"
