# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The one rule for "a number" in this package.

A real int or float, never a bool, and where it matters finite. Each caller words its
own refusal (parameter, state, input).
"""

from __future__ import annotations

import math
from typing import Any


def real_number(value: Any) -> float:
    """
    Return ``value`` as a float, refusing anything but an int or float.

    Raises TypeError otherwise; a bool is refused too (an int subclass, but ``true`` is
    never a mass).
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(f"{type(value).__name__} is not a number")
    return float(value)


def finite_number(value: Any) -> float:
    """:func:`real_number`, and ValueError if it is NaN or infinite."""
    number = real_number(value)
    if not math.isfinite(number):
        raise ValueError(f"{number!r} is not finite")
    return number
