# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
What an altimeter's ``sensor_msgs/Range`` reading means (REP 117).

A reading is a tip height above the mudline:

* a finite ``range`` >= 0 is the height (m); when the sensor declares a span
  (finite ``max_range`` > ``min_range``) a reading outside it is refused;
* ``-Inf`` is "too close to measure" (REP 117): the mudline is nearer than the
  sensor's ``min_range``; for an altimeter that is the tip at (or within ``min_range``
  of) the mudline, taken as the height 0, which the tracker reads as "at or below the
  mudline" (rule Z in :mod:`.dead_reckoning`: a 0 never restarts the depth of a drop
  that has one);
* a range of exactly 0 while the sensor declares ``min_range`` > 0 is the same case
  (such a sensor cannot measure 0);
* ``+Inf`` is "no return" (REP 117): nothing within the span, e.g. a buried altimeter
  without echo: no height at all; the reading is ignored (counted), not refused;
* NaN and anything else are refused.
"""

from __future__ import annotations

import math
from typing import Any

from .inputs import HEIGHT, InputRejected, finite

MEASURED, TOO_CLOSE, NO_RETURN = "measured", "too close", "no return"


def read_range(range_m: Any, min_range: float | None = None,
               max_range: float | None = None) -> tuple[float | None, str]:
    """
    Read an altimeter range as a height and its meaning.

    (height m or None for no return, meaning: MEASURED, TOO_CLOSE or NO_RETURN);
    raises InputRejected (drop_height) naming the value and the rule.
    """
    if isinstance(range_m, float) and math.isinf(range_m):
        return (None, NO_RETURN) if range_m > 0 else (0.0, TOO_CLOSE)
    value = finite(HEIGHT, "range", range_m, "m")
    if value < 0.0:
        raise InputRejected(HEIGHT, f"range = {value!r} m: must be >= 0 "
                                    "(height of the tip above the mudline)")
    declared_min = (min_range is not None and math.isfinite(min_range) and min_range > 0.0)
    if value == 0.0 and declared_min:
        return 0.0, TOO_CLOSE
    if (min_range is not None and max_range is not None
            and math.isfinite(min_range) and math.isfinite(max_range)
            and max_range > min_range and not (min_range <= value <= max_range)):
        raise InputRejected(HEIGHT, f"range = {value!r} m: outside the sensor's "
                                    f"span [{min_range:g}, {max_range:g}] m")
    return value, MEASURED
