# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The node's callbacks that must never raise into the executor, and its parameter interface.

:class:`ParameterInterface` holds the node's three parameter callbacks (pre-set: integers
to doubles and a refusal counted; on-set: the schema's check; post-set: applied) and the
soil path through them; the node composes one.
"""

from __future__ import annotations

import functools
from typing import Any

from rcl_interfaces.msg import SetParametersResult
from rclpy.parameter import Parameter

from anchor_predictor.physics.schema.entries import ALL_SPECS
from anchor_predictor.ros.descriptors import as_declared_type, model_parameter
from anchor_predictor.tracking import (FRAME_ID_NAME, PARAMETER, SETTING_SPECS_BY_NAME, SOIL,
                                       InputRejected)

OUR_NAMES = set(ALL_SPECS) | set(SETTING_SPECS_BY_NAME) | {FRAME_ID_NAME}


def guarded(kind: str | None, fallback=lambda self, *args: None):
    """
    Make a callback that never raises into the executor.

    An unexpected exception is handed to ``self._unexpected`` (logged and, for an input
    ``kind``, counted as a rejected input); the callback then returns
    ``fallback(self, *args)``.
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


def _changes(parameters: list[Parameter]) -> dict[str, Any]:
    return {p.name: p.value for p in parameters if p.name in OUR_NAMES}


class ParameterInterface:
    """
    The parameter callbacks of one node, registered on it.

    ``node`` provides ``tracker`` (None while unconfigured: then any change rclpy's
    descriptors let through is taken, and configure checks the set), ``active``,
    ``now_ns()``, ``log_rejection(kind, reason)``,
    ``publish_status()``, ``settings_applied(params, settings)`` and
    ``_unexpected(kind, where, exc)``. A change is a ``parameter`` change unless it comes
    through :meth:`set_soil`: rclpy runs the callbacks inside ``set_parameters_atomically``,
    so only the caller knows where a change came from, and ``_origin`` carries that into
    them for the length of the call.
    """

    def __init__(self, node):
        self._node = node
        self._origin = PARAMETER
        node.add_pre_set_parameters_callback(self._pre_set)
        node.add_on_set_parameters_callback(self._on_set)
        node.add_post_set_parameters_callback(self._post_set)

    def set_soil(self, changes: dict[str, float]) -> SetParametersResult:
        """Set the changes of a checked soil message, all or nothing, as soil changes."""
        self._origin = SOIL
        try:
            return self._node.set_parameters_atomically(
                [model_parameter(name, value) for name, value in changes.items()])
        finally:
            self._origin = PARAMETER

    def _unexpected(self, kind: str | None, where: str, exc: Exception) -> None:
        self._node._unexpected(self._origin if kind == PARAMETER else kind, where, exc)

    @guarded(PARAMETER, fallback=lambda self, parameters: parameters)
    def _pre_set(self, parameters: list[Parameter]) -> list[Parameter]:
        """
        Convert integers to doubles and count a change that will be refused.

        Integer arrays become double arrays too (as_declared_type); the refused change is
        counted and logged here, before rclpy's own range check could refuse it unseen (a
        soil change is counted by the soil path).
        """
        out = [as_declared_type(p) for p in parameters]
        changes = _changes(out)
        node = self._node
        if changes and self._origin == PARAMETER and node.tracker is not None:
            try:
                node.tracker.check_parameters(changes)
            except InputRejected as exc:
                node.tracker.reject(PARAMETER, exc.reason, node.now_ns())
                node.log_rejection(PARAMETER, exc.reason)
                node.publish_status()
        return out

    @guarded(PARAMETER, fallback=lambda self, parameters: SetParametersResult(
        successful=False, reason="internal error checking the change (see the log)"))
    def _on_set(self, parameters: list[Parameter]) -> SetParametersResult:
        changes = _changes(parameters)
        if changes and self._node.tracker is not None:
            try:
                self._node.tracker.check_parameters(changes)
            except InputRejected as exc:
                return SetParametersResult(successful=False, reason=exc.reason)
        return SetParametersResult(successful=True)

    @guarded(PARAMETER)
    def _post_set(self, parameters: list[Parameter]) -> None:
        changes = _changes(parameters)
        node = self._node
        if not changes or node.tracker is None:
            return      # unconfigured: configure reads and checks them all
        params, settings = node.tracker.check_parameters(changes)
        # Inactive: applied, and predicted from at activate (nothing is published now).
        rerun = node.tracker.apply(params, settings, node.now_ns(), kind=self._origin,
                                   rerun=node.active)
        node.settings_applied(params, settings)
        if self._origin == PARAMETER:
            node.get_logger().info("parameters set: " + ", ".join(
                f"{k} = {v!r}" for k, v in changes.items())
                + ("; re-predicting" if rerun else ""))
        node.publish_status()
