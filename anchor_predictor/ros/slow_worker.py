# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
A worker thread that has slow requests computed in a child process.

The band and the plan workers of the node (ros.band_worker, ros.plan_worker) share this
loop: take the newest request from a one-slot queue, have it computed in a child process
(tracking.band_process: its own GIL and core), record the outcome, let the subclass
publish it, then call ``published`` (to publish the status). The point prediction never
waits for it.
"""

from __future__ import annotations

import threading

from anchor_predictor.tracking.band_process import BandProcess


class SlowWorker:
    """
    Slot, thread and child process of one slow output of a node.

    ``what`` names the output in the thread name and in the log lines; ``published`` is
    called after every outcome; ``log`` reports a failure (one line). Subclasses
    implement ``_deliver(request, done)`` (publish one computed outcome).
    """

    def __init__(self, node, slot, what: str, published, log):
        self._node, self._published, self._log = node, published, log
        self._what = what
        self.slot = slot
        self._process = BandProcess()
        self._stopping = False
        self._thread = threading.Thread(target=self._work, name=f"anchor_predictor_{what}")

    def _start(self) -> None:
        """Start the thread (the subclass calls it at the end of its ``__init__``)."""
        self._thread.start()

    def _deliver(self, request, done) -> None:
        """Publish one computed outcome (worker thread)."""
        raise NotImplementedError

    def _work(self) -> None:
        while True:
            request = self.slot.take()
            if request is None:
                return
            try:
                done = self._process.compute(request)
                self.slot.record(done)
                self._deliver(request, done)
                self._published()
            except Exception as exc:  # noqa: BLE001 -- the worker lives on
                if not self._stopping:
                    self._log(f"{self._what} worker: unexpected "
                              f"{type(exc).__name__}: {exc}")

    def close(self, timeout: float) -> None:
        """Stop the thread and the child process."""
        self._stopping = True
        self.slot.stop()
        self._process.close()
        self._thread.join(timeout)
