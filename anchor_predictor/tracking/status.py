# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""Health in diagnostic_msgs terms, and the rule for when a status is published."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

# Diagnostic levels, as diagnostic_msgs/DiagnosticStatus.
OK, WARN, ERROR = 0, 1, 2

# Why no new prediction comes while the last one stays on the latched topics (WARN).
INPUTS_STALE = "inputs stale (older than node.input_timeout); last prediction kept"
NO_FRESH_HEIGHT = ("no fresh drop_height (older than node.input_timeout): "
                   "last prediction kept")
# Rule Z (tracking/dead_reckoning.py): ranges of 0 arrive, but the depth below the mudline
# is not known from them; prefixed with why the dead reckoning does not give it.
ZERO_RANGE_HELD = ("drop_height 0 (at or below the mudline) cannot restart the depth: "
                   "last prediction kept until a height above the mudline or a reset")


@dataclass(frozen=True)
class Status:
    """
    Health in diagnostic_msgs terms.

    Level OK/WARN/ERROR, one-line message, key values (strings).
    """

    level: int
    message: str
    values: tuple[tuple[str, str], ...]


def fmt(value: float | None, digits: int = 4) -> str:
    return "" if value is None else f"{value:.{digits}f}"


class StatusGate:
    """
    When a status goes out on /diagnostics.

    The node and the replay alike: when forced (the ``node.diagnostic_period`` tick) or
    when its level or message differs from the last one that went out.
    """

    def __init__(self):
        self._last: tuple[int, str] | None = None

    def changed(self, status: Status) -> bool:
        """
        Return True if ``status`` differs in level or message from the last one out.

        Records nothing: checked on a headline (:meth:`Health.status` without values),
        which is all the comparison needs, before the whole status is built.
        """
        return (status.level, status.message) != self._last

    def admit(self, status: Status, force: bool = False) -> bool:
        """Return True if ``status`` is to be published now (and is then the last one)."""
        key = (status.level, status.message)
        if not force and key == self._last:
            return False
        self._last = key
        return True

    def admit_built(self, status_of: Callable[[bool], Status],
                    force: bool = False) -> Status | None:
        """
        Return the status to publish now (then the last one), or None.

        ``status_of(values)`` builds it; unforced, its headline (``values`` False: no key
        values, most of the cost) decides first, so an unchanged status costs only that.
        """
        if not force and not self.changed(status_of(False)):
            return None
        status = status_of(True)
        return status if self.admit(status, force) else None
