# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""Topic names as a bag holds them: absolute, as ``ros2 bag record`` writes them."""


def absolute_topic(name: str) -> str:
    """Return ``name`` under the root namespace (a leading slash added if missing)."""
    return name if name.startswith("/") else "/" + name
