# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The slow work (band, drop plan) computed in a process of its own.

So that it never holds the node's GIL.

A worker thread (the band's, the plan's) hands a request to its :class:`BandProcess`
and waits (the wait releases the GIL); the child, ``python -m
anchor_predictor.tracking.band_process``, computes ``predict_band`` for a state request
or ``plan_drop`` for a :class:`~.plan.PlanRequest` (its ensembles cached across
requests, as in-process) and answers. Messages are pickles with an 8-byte length prefix on the
child's stdin and stdout. No rclpy in the child: it imports the physics only.
"""

from __future__ import annotations

import os
import pickle
import signal
import struct
import subprocess
import sys
from typing import IO, cast

from .band import BandDone, compute_band
from .plan import PlanDone, PlanRequest, compute_plan
from .requests import Request

_LENGTH = struct.Struct("<Q")
NICENESS = 19


def _send(stream: IO[bytes], obj: Request | PlanRequest | BandDone | PlanDone) -> None:
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(_LENGTH.pack(len(data)) + data)
    stream.flush()


def _receive(stream: IO[bytes]) -> object:
    head = stream.read(_LENGTH.size)
    if len(head) < _LENGTH.size:
        raise EOFError("band process closed")
    (size,) = _LENGTH.unpack(head)
    data = stream.read(size)
    if len(data) < size:
        raise EOFError("band process closed")
    return pickle.loads(data)


class BandProcess:
    """Client of the child process, started at the first request."""

    def __init__(self) -> None:
        self._proc: subprocess.Popen[bytes] | None = None

    def compute(self, request: Request | PlanRequest) -> BandDone | PlanDone:
        """predict_band for ``request`` in the child (started if need be)."""
        proc = self._proc
        if proc is None or proc.poll() is not None:
            proc = self._proc = subprocess.Popen(
                [sys.executable, "-m", "anchor_predictor.tracking.band_process"],
                stdin=subprocess.PIPE, stdout=subprocess.PIPE)
        stdin, stdout = _pipes(proc)
        try:
            _send(stdin, request)
            # The child answers what compute() returns for the request.
            return cast("BandDone | PlanDone", _receive(stdout))
        except (EOFError, OSError, ValueError) as exc:  # ValueError: closed under us
            self.close()
            if isinstance(request, PlanRequest):
                return PlanDone(request, None, f"plan process failed: {exc}", 0.0)
            return BandDone(request.seq, None, f"band process failed: {exc}", 0.0)

    def close(self, timeout: float = 0.5) -> None:
        proc, self._proc = self._proc, None
        if proc is None:
            return
        proc.terminate()
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        for stream in _pipes(proc):
            try:
                stream.close()
            except OSError:
                pass


def _pipes(proc: subprocess.Popen[bytes]) -> tuple[IO[bytes], IO[bytes]]:
    """Return the child's stdin and stdout: pipes (PIPE at the start), never None."""
    return cast("IO[bytes]", proc.stdin), cast("IO[bytes]", proc.stdout)


def compute(request: Request | PlanRequest) -> BandDone | PlanDone:
    """Compute what ``request`` asks for: a drop plan or the band of a state."""
    if isinstance(request, PlanRequest):
        return compute_plan(request)
    return compute_band(request)


def serve(stdin: IO[bytes] | None = None, stdout: IO[bytes] | None = None) -> int:
    """Run the child's loop: a request in, its BandDone out, until stdin closes."""
    # Ctrl-C in a terminal reaches the whole process group: the node ends the child.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # Below the node in CPU priority: on a busy machine the point prediction goes first.
    try:
        os.nice(NICENESS)
    except OSError:
        pass
    stdin = stdin or sys.stdin.buffer
    stdout = stdout or sys.stdout.buffer
    while True:
        try:
            # The node sends what compute() takes (BandProcess.compute).
            request = cast("Request | PlanRequest", _receive(stdin))
        except EOFError:
            return 0
        _send(stdout, compute(request))


if __name__ == "__main__":
    sys.exit(serve())
