# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
What the tracker is fed and what it says back.

Input kinds, refusals, accepted samples and the outcome of one input.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from anchor_predictor.physics.schema.numbers import finite_number

# Input kinds, as they appear in rejections and diagnostics.
HEIGHT, SPEED, SOIL, PARAMETER = "drop_height", "speed", "soil", "parameter"


class InputRejected(ValueError):
    """
    An input the tracker refuses.

    ``kind`` is one of drop_height, speed, soil, parameter; the message is one line
    naming the value and the rule.
    """

    def __init__(self, kind: str, reason: str):
        super().__init__(f"{kind} rejected: {reason}")
        self.kind = kind
        self.reason = reason


@dataclass(frozen=True)
class Sample:
    """One accepted measurement: stamp (ns) and value (m for heights, m/s downward for speeds)."""

    stamp_ns: int
    value: float


@dataclass(frozen=True)
class Outcome:
    """
    What became of one input.

    Accepted (maybe with a new request), ignored, or rejected with a reason.
    """

    accepted: bool
    kind: str
    reason: str = ""
    requested: bool = False     # a new prediction request is pending because of it
    reset: str = ""             # non-empty: the inputs were reset first (why)
    ignored: bool = False       # not used and not an error (reordered sample)


def finite(kind: str, what: str, value: Any, unit: str) -> float:
    """``value`` as a finite float, or InputRejected naming ``what`` and the rule."""
    try:
        return finite_number(value)
    except TypeError:
        raise InputRejected(kind, f"{what} = {value!r}: must be a number ({unit})") from None
    except ValueError:
        raise InputRejected(kind, f"{what} = {float(value)!r} {unit}: must be finite") \
            from None


def vertical_speed(vz: Any, upward_tolerance: float) -> float:
    """
    Return ``twist.linear.z`` (m/s, z up, REP 103) as a finite float.

    InputRejected unless finite and at most ``upward_tolerance`` (m/s) upward: heave of
    a hanging anchor within it is taken as at rest by the caller.
    """
    value = finite(SPEED, "twist.linear.z", vz, "m/s")
    if value > upward_tolerance:
        raise InputRejected(SPEED, f"twist.linear.z = {value!r} m/s: upward "
                                   f"faster than node.upward_speed_tolerance "
                                   f"= {upward_tolerance:g} m/s (z is up, REP 103)")
    return value
