# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The start state of a prediction, checked: one of impact speed, drop height, tip depth.

Shared by the scalar prediction (``predictor``) and the band (``studies.band``), so that both
refuse the same starts with the same words. Units: m (tip depth, positive below the
mudline; drop height above it), m/s (downward speed).
"""

from __future__ import annotations

from anchor_predictor.physics.schema.numbers import finite_number

# Start states beyond these are no installation (and would overflow the arithmetic).
MAX_SPEED_M_S = 500.0
MAX_HEIGHT_M = 12000.0
MAX_TIP_DEPTH_M = 10000.0


class PredictionError(ValueError):
    """A start state the model cannot predict from (bad value, or no rest reached)."""


def _finite(name: str, value, unit: str, limit: float) -> float:
    try:
        value = finite_number(value)
    except (TypeError, ValueError):
        raise PredictionError(f"{name} = {value!r}: must be a finite number") from None
    if value < 0.0:
        raise PredictionError(f"{name} = {value!r} {unit}: must be >= 0")
    if value > limit:
        raise PredictionError(f"{name} = {value!r} {unit}: must be <= {limit:g}")
    return float(value)


def start_state(impact_speed=None, drop_height=None, tip_depth=None, speed=None
                ) -> tuple[float, float]:
    """
    Return the checked start state (tip depth m, downward speed m/s) of a prediction.

    Exactly one of impact_speed, drop_height, tip_depth (keywords as :func:`predict`);
    raises PredictionError naming the value and the rule.
    """
    given = [name for name, v in (("impact_speed", impact_speed),
                                  ("drop_height", drop_height),
                                  ("tip_depth", tip_depth)) if v is not None]
    if len(given) != 1:
        raise PredictionError("give exactly one of impact_speed, drop_height, tip_depth"
                              f" (got {', '.join(given) or 'none'})")
    if impact_speed is not None:
        if speed is not None:
            raise PredictionError("speed goes with drop_height or tip_depth, "
                                  "not with impact_speed")
        return 0.0, _finite("impact_speed", impact_speed, "m/s", MAX_SPEED_M_S)
    u0 = 0.0 if speed is None else _finite("speed", speed, "m/s", MAX_SPEED_M_S)
    if drop_height is not None:
        # 0.0 - height: never -0.0.
        return 0.0 - _finite("drop_height", drop_height, "m", MAX_HEIGHT_M), u0
    return _finite("tip_depth", tip_depth, "m", MAX_TIP_DEPTH_M), u0


def checked_start(samples: int | None, water_samples: int, *start) -> tuple[float, float]:
    """Return :func:`start_state` of ``start`` once the grid sizes pass (None: no grid)."""
    if samples is not None and (samples < 2 or water_samples < 1):
        raise PredictionError("samples must be >= 2 and water_samples >= 1")
    return start_state(*start)
