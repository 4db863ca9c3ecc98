# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""Penetration prediction for dynamically installed anchors in clay (README.md)."""


def __getattr__(name: str) -> str:
    """Return ``__version__``, the installed distribution's version (package.xml's)."""
    # Looked up at first use, not at import: loading importlib.metadata takes 17-30 ms,
    # which would delay the executables' early stop-signal handlers (ros/entry.py). The
    # installed metadata, not package.xml: a colcon install has none beside the package.
    if name == "__version__":
        from importlib.metadata import version
        globals()[name] = version(__name__)
        return globals()[name]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
