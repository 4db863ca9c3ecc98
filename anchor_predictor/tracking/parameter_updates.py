# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The tracker's parameter side: checking and applying parameter, setting and soil changes.

:class:`ParameterUpdates` is the half of a :class:`~anchor_predictor.tracking.tracker.Tracker`
that takes new parameters (``ros2 param set``, the soil topic, the replay's soil
messages): each change is checked against the one schema exactly as the node's
parameter callbacks check it, then installed, and a changed parameter set re-runs the
prediction from the current state. Methods ending in ``_locked`` run under the
tracker's lock.
"""

from __future__ import annotations

from typing import Any, Mapping

from anchor_predictor.physics.parameters import (ALL_SPECS, ParameterError, Parameters,
                                                 make_parameters)

from .inputs import PARAMETER, SOIL, InputRejected, Outcome
from .settings import SETTING_PREFIXES, Settings
from .soil_messages import parse_soil


class ParameterUpdates:
    """Checks and installs parameter, setting and soil changes (see the module doc)."""

    def check_parameters(self, changes: Mapping[str, Any]) -> tuple[Parameters, Settings]:
        """
        Check the parameter set and settings that ``changes`` would give.

        The parameter set and settings that ``changes`` (dotted names: model
        parameters and ``node.*``) would give; raises InputRejected (kind parameter)
        with the schema's reason. Names of neither kind are ignored (use_sim_time,
        qos_overrides.*).
        """
        with self._cv:
            params, settings = self.params, self.settings
        model = {k: v for k, v in changes.items() if k in ALL_SPECS}
        node = {k: v for k, v in changes.items() if k.startswith(SETTING_PREFIXES)}
        try:
            if model:
                values = params.as_dict()
                values.update(model)
                params = make_parameters(values)
            if node:
                settings = settings.updated(node)
        except ParameterError as exc:
            raise InputRejected(PARAMETER, str(exc)) from None
        return params, settings

    def check_soil(self, text: Any) -> dict[str, float]:
        """
        Check the changes of a soil message against the current set.

        The changes of a soil message, validated against the current set exactly as a
        parameter change is; raises InputRejected (kind soil).
        """
        return self._checked_soil(text)[0]

    def _checked_soil(self, text: Any) -> tuple[dict[str, float], Parameters]:
        """Return the changes of a soil message and the parameter set they give."""
        changes = parse_soil(text)
        try:
            params, _ = self.check_parameters(changes)
        except InputRejected as exc:
            raise InputRejected(SOIL, exc.reason) from None
        return changes, params

    def apply(self, params: Parameters | None = None, settings: Settings | None = None,
              now_ns: int | None = None, kind: str = PARAMETER) -> bool:
        """
        Install a validated parameter set and/or settings.

        Install a validated parameter set and/or settings; a changed parameter set
        re-runs the prediction from the current state. Returns True if a request is
        pending because of it.
        """
        with self._cv:
            self._rejections.pop(kind, None)
            if settings is not None:
                self.settings = settings
            if params is None or params == self.params:
                return False
            self.params = params
            return self._schedule_locked("parameters", now_ns)

    def soil(self, text: Any, now_ns: int | None = None) -> Outcome:
        """
        Validate and apply a soil message in one step.

        Validate and apply a soil message in one step (what the replay uses; the
        node goes through its parameter interface instead, so the change shows in its
        parameters).
        """
        try:
            _, params = self._checked_soil(text)
        except InputRejected as exc:
            with self._cv:
                return self._reject_locked(exc, now_ns)
        requested = self.apply(params, now_ns=now_ns, kind=SOIL)
        return Outcome(True, SOIL, requested=requested)

    def reject(self, kind: str, reason: str, now_ns: int | None = None) -> None:
        """Count and show a rejection decided outside (e.g. by rclpy's descriptor)."""
        with self._cv:
            self._reject_locked(InputRejected(kind, reason), now_ns)
