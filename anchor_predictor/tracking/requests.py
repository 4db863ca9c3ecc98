# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""Prediction requests (a state to predict from) and their results."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import final

from anchor_predictor.physics.prediction.predictor import Prediction, predict
from anchor_predictor.physics.schema.parameters import Parameters


@dataclass(frozen=True)
class Request:
    """A state to predict from, with the parameter set to use."""

    seq: int
    params: Parameters
    drop_height: float | None   # m, tip above the mudline; None for a state in the soil
    speed: float                # m/s, downward
    stamp_ns: int               # newest measurement used
    height_stamp_ns: int        # the height paired, or dead reckoned from
    speed_stamp_ns: int | None  # None: no speed yet, hanging at rest assumed
    trigger: str                # the input that caused it: drop_height, speed, parameters
    tip_depth: float | None = None  # m below the mudline (> 0): dead-reckoned soil state
    source: str = "altimeter"   # "altimeter" (paired height) or "dead reckoning"

    @property
    def in_soil(self) -> bool:
        return self.tip_depth is not None


# Final (never subclassed, no __bool__): mypy then knows a Result is true, so that
# ``result and result.final_depth`` is the depth or None (tracking.health).
@final
@dataclass(frozen=True)
class Result:
    """The last finished prediction (SI units) and what it was made from."""

    request: Request
    final_depth: float
    impact_speed: float | None      # None: predicted from a state in the soil
    time_to_rest: float
    time_to_impact: float | None    # None: predicted from a state in the soil
    max_speed: float
    compute_s: float
    # The final depth lies below the site profile's last point (docs/model.md C11).
    beyond_profile: bool = False


def predict_request(request: Request) -> Prediction:
    """Return the library prediction for a request (raises PredictionError)."""
    if request.tip_depth is not None:
        return predict(request.params, tip_depth=request.tip_depth, speed=request.speed)
    return predict(request.params, drop_height=request.drop_height, speed=request.speed)


def timed_prediction(request: Request) -> tuple[Prediction, float]:
    """
    Return the library prediction for a request and the time it took.

    The time is the model call's, in s (the diagnostics' compute_time; a measurement, not
    a decision, hence perf_counter).
    Raises as :func:`predict_request`.
    """
    started = time.perf_counter()
    prediction = predict_request(request)
    return prediction, time.perf_counter() - started
