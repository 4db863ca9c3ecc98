# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""Health in diagnostic_msgs terms, and the rule for when a status is published."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from anchor_predictor.stamps import NS_PER_S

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


# Message changes (same level) that go out at once per diagnostic period; more wait for
# the next period. Sporadic changes (a refused parameter, a new phase) are seen at once,
# a message that changes with every input is bounded.
MESSAGE_BURST = 3


class StatusGate:
    """
    When a status goes out on /diagnostics.

    The node and the replay alike: when forced (the ``node.diagnostic_period`` tick), at
    once when its level differs from the last one out, and when only its message differs,
    at once for the first :data:`MESSAGE_BURST` such changes in a window of ``period_s``
    (the diagnostic period) of node time, later ones at the start of the next window: a
    message that changes with every input (a refusal naming each stamp, alternating
    topics) goes out a few times per period plus the tick, not with every input.
    ``period_s`` 0 (or no clock): every change at once.
    """

    def __init__(self) -> None:
        self._last: tuple[int, str] | None = None
        self._window_ns: int | None = None   # start of the current window
        self._in_window = 0                  # message changes out in it

    def changed(self, status: Status, now_ns: int | None = None,
                period_s: float = 0.0) -> bool:
        """
        Return True if ``status`` is due unforced: its level, or its message within budget.

        Records nothing: checked on a headline (:meth:`Health.status` without values),
        which is all the comparison needs, before the whole status is built.
        """
        if self._last is None:
            return True
        level, message = self._last
        if status.level != level:
            return True
        if status.message == message:
            return False
        return self._window_open(now_ns, period_s) or self._in_window < MESSAGE_BURST

    def _window_open(self, now_ns: int | None, period_s: float) -> bool:
        """Return True if a new window starts at ``now_ns`` (or no budget applies)."""
        return not now_ns or not period_s or self._window_ns is None or \
            not 0 <= now_ns - self._window_ns < period_s * NS_PER_S

    def admit(self, status: Status, force: bool = False, now_ns: int | None = None,
              period_s: float = 0.0) -> bool:
        """Return True if ``status`` is to be published now (and is then the last one)."""
        if not force and not self.changed(status, now_ns, period_s):
            return False
        if self._last is not None and status.level == self._last[0] \
                and status.message != self._last[1] and not force:
            if self._window_open(now_ns, period_s):
                self._window_ns, self._in_window = now_ns or None, 0
            self._in_window += 1
        self._last = (status.level, status.message)
        return True

    def admit_built(self, status_of: Callable[[bool], Status], force: bool = False,
                    now_ns: int | None = None, period_s: float = 0.0) -> Status | None:
        """
        Return the status to publish now (then the last one), or None.

        ``status_of(values)`` builds it; unforced, its headline (``values`` False: no key
        values, most of the cost) decides first, so an unchanged status costs only that.
        """
        if not force and not self.changed(status_of(False), now_ns, period_s):
            return None
        status = status_of(True)
        return status if self.admit(status, force, now_ns, period_s) else None
