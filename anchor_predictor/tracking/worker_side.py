# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The tracker's worker side: taking the pending request and recording its outcome.

:class:`WorkerSide` is the half of a :class:`~anchor_predictor.tracking.tracker.Tracker`
that the prediction worker talks to (the node's worker thread, or the replay in its own
thread through :meth:`WorkerSide.run_pending`): one request at most is pending, and the
result of a prediction becomes the tracker's last result.
"""

from __future__ import annotations

from anchor_predictor.physics.prediction import Prediction, PredictionError

from .requests import Request, Result, timed_prediction


class WorkerSide:
    """Hands the pending request to the worker and records the outcome."""

    def take(self, timeout: float | None = None) -> Request | None:
        """
        Take the pending request, waiting up to ``timeout`` s.

        The pending request (taken: no longer pending), waiting up to ``timeout`` s
        (None: until one comes or :meth:`stop`); None if there is none or stopped.
        """
        with self._cv:
            if not self._cv.wait_for(lambda: self._pending is not None or self._stopped,
                                     timeout):
                return None
            if self._stopped:
                return None
            request, self._pending = self._pending, None
            return request

    def done(self, request: Request, prediction: Prediction | None = None,
             error: str = "", compute_s: float = 0.0) -> Result | None:
        """Record the outcome of a taken request: a prediction, or the error text."""
        with self._cv:
            if prediction is None:
                self._prediction_failed_locked(error or "prediction failed")
                return None
            self._prediction_error = ""
            self.predictions_made += 1
            impact = (None if prediction.impact_speed is None
                      else float(prediction.impact_speed))
            if impact is not None:
                self.last_impact_speed = impact
            self.last_result = Result(request, prediction.final_depth, impact,
                                      prediction.time_to_rest,
                                      None if prediction.time_to_impact is None
                                      else float(prediction.time_to_impact),
                                      prediction.max_speed, compute_s,
                                      bool(prediction.beyond_profile))
            return self.last_result

    def run_pending(self) -> tuple[Request, Prediction | None, str] | None:
        """
        Take and compute the pending request in the calling thread.

        Take and compute the pending request in the calling thread (replay, tests):
        (request, prediction or None, error) or None when nothing is pending.
        """
        request = self.take(timeout=0)
        if request is None:
            return None
        try:
            prediction, compute_s = timed_prediction(request)
        except PredictionError as exc:
            self.done(request, error=str(exc))
            return request, None, str(exc)
        self.done(request, prediction, compute_s=compute_s)
        return request, prediction, ""

    def stop(self) -> None:
        """Wake the worker for good: :meth:`take` returns None from now on."""
        with self._cv:
            self._stopped = True
            self._cv.notify_all()

    @property
    def stopped(self) -> bool:
        return self._stopped
