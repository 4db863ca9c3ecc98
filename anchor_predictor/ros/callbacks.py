# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The node's callbacks that must never raise into the executor, and its parameter callbacks.

The node's callbacks that must never raise into the executor, and its parameter
callbacks (pre-set: integers to doubles and a refusal counted; on-set: the schema's
check; post-set: applied), as a mixin of :class:`anchor_predictor.ros.node.PredictorNode`.
"""

from __future__ import annotations

import functools
from typing import Any

from rcl_interfaces.msg import SetParametersResult
from rclpy.parameter import Parameter

from anchor_predictor.physics.parameters import ALL_SPECS
from anchor_predictor.ros.descriptors import as_declared_type
from anchor_predictor.tracking import (FRAME_ID_NAME, PARAMETER, SETTING_SPECS_BY_NAME,
                                       InputRejected)

OUR_NAMES = set(ALL_SPECS) | set(SETTING_SPECS_BY_NAME) | {FRAME_ID_NAME}


def guarded(kind: str | None, fallback=lambda self, *args: None):
    """
    Make a callback that never raises into the executor.

    A callback that never raises into the executor: an unexpected exception is
    logged and, for an input (``kind``; PARAMETER: the kind being set), counted as a
    rejected input; the callback then returns ``fallback(self, *args)``.
    """
    def wrap(method):
        @functools.wraps(method)
        def guarded(self, *args):
            try:
                return method(self, *args)
            except Exception as exc:  # noqa: BLE001 -- the node must outlive any input
                self._unexpected(kind, method.__name__, exc)
                return fallback(self, *args)
        return guarded
    return wrap


class ParameterCallbacks:
    """The parameter callbacks of the node (uses its tracker, logger and status)."""

    @staticmethod
    def _changes(parameters: list[Parameter]) -> dict[str, Any]:
        return {p.name: p.value for p in parameters if p.name in OUR_NAMES}

    @guarded(PARAMETER, fallback=lambda self, parameters: parameters)
    def _pre_set(self, parameters: list[Parameter]) -> list[Parameter]:
        """
        Convert integers to doubles and count a change that will be refused.

        Integers become doubles and integer arrays double arrays (as_declared_type); a
        change that will be refused is counted and logged here, before rclpy's own range
        check could refuse it unseen.
        """
        out = [as_declared_type(p) for p in parameters]
        changes = self._changes(out)
        if changes and self._setting_kind == PARAMETER:
            try:
                self.tracker.check_parameters(changes)
            except InputRejected as exc:
                self.tracker.reject(PARAMETER, exc.reason, self._now_ns())
                self._log_rejection(PARAMETER, exc.reason)
                self._publish_status()
        return out

    @guarded(PARAMETER, fallback=lambda self, parameters: SetParametersResult(
        successful=False, reason="internal error checking the change (see the log)"))
    def _on_set(self, parameters: list[Parameter]) -> SetParametersResult:
        changes = self._changes(parameters)
        if changes:
            try:
                self.tracker.check_parameters(changes)
            except InputRejected as exc:
                return SetParametersResult(successful=False, reason=exc.reason)
        return SetParametersResult(successful=True)

    @guarded(PARAMETER)
    def _post_set(self, parameters: list[Parameter]) -> None:
        changes = self._changes(parameters)
        if not changes:
            return
        params, settings = self.tracker.check_parameters(changes)
        period = self.tracker.settings.diagnostic_period
        rerun = self.tracker.apply(params, settings, self._now_ns(), kind=self._setting_kind)
        self._plan.update(params, settings)   # the drop plan, if these change it
        if settings.diagnostic_period != period:
            self._diag_timer.cancel()
            self.destroy_timer(self._diag_timer)
            self._diag_timer = self.create_timer(settings.diagnostic_period,
                                                 self._periodic_status)
        if self._setting_kind == PARAMETER:
            self.get_logger().info("parameters set: " + ", ".join(
                f"{k} = {v!r}" for k, v in changes.items())
                + ("; re-predicting" if rerun else ""))
        self._publish_status()
