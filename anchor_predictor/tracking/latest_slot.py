# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
A one-item queue that keeps only the newest: the slow workers' coalescing rule.

A worker that takes a while (the band, the drop plan) must never queue behind itself:
an item offered while one waits replaces it (and is counted); the worker always takes
the newest. It has a lock of its own and never calls out while holding it, so that it
may be entered with another lock held (the tracker's: see its lock rules). No rclpy here.
"""

from __future__ import annotations

import threading
from typing import Generic, TypeVar

# What is offered (never None: None is the empty slot) and what the worker records.
ItemT = TypeVar("ItemT")
ResultT = TypeVar("ResultT")


class LatestSlot(Generic[ItemT, ResultT]):
    """The newest item offered, for one worker thread (see the module doc)."""

    def __init__(self) -> None:
        self._cv = threading.Condition()
        self._pending: ItemT | None = None
        self._stopped = False
        self._computing = False
        self.last: ResultT | None = None  # the last result recorded
        self.coalesced = 0      # items replaced before the worker took them
        self.computed = 0

    def offer(self, item: ItemT) -> None:
        """Put ``item`` in the slot, replacing one still waiting."""
        with self._cv:
            if self._pending is not None:
                self.coalesced += 1
            self._pending = item
            self._cv.notify()

    def take(self, timeout: float | None = None) -> ItemT | None:
        """Take the newest item offered (waits); None once stopped (or on timeout)."""
        with self._cv:
            self._cv.wait_for(lambda: self._pending is not None or self._stopped, timeout)
            if self._stopped or self._pending is None:
                return None
            item, self._pending = self._pending, None
            self._computing = True
            return item

    def clear(self) -> bool:
        """Drop the item waiting, if any; return True if there was one."""
        with self._cv:
            waiting, self._pending = self._pending is not None, None
            return waiting

    def record(self, result: ResultT) -> None:
        """Make a finished result ``last``."""
        with self._cv:
            self.last = result
            self._computing = False
            self.computed += 1

    def stop(self) -> None:
        """Wake the worker for good: :meth:`take` returns None from now on."""
        with self._cv:
            self._stopped = True
            self._cv.notify_all()

    @property
    def stopped(self) -> bool:
        return self._stopped

    def snapshot(self) -> tuple[ResultT | None, bool]:
        """Return (last result, a computation in progress), consistently."""
        with self._cv:
            return self.last, self._computing
