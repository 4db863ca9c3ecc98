# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
What the benchmark scripts share: timing, the machine line, the ROS isolation.

The scripts run as ``python scripts/benchmark_*.py``, so this folder is on ``sys.path``
and they import this module as ``bench_common``.
"""

from __future__ import annotations

import gc
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def timed_runs(call, repeat: int, warmup: int, clock=time.perf_counter) -> list[float]:
    """
    Return the times (s, by ``clock``) of ``repeat`` calls of ``call()`` after ``warmup``.

    The garbage collector is paused while timing so that a collection triggered by an
    earlier allocation does not land in one repetition and skew the spread. ``clock`` is
    wall time (perf_counter) or this process's CPU time (process_time, which a loaded
    machine does not inflate).
    """
    for _ in range(warmup):
        call()
    times = []
    gc.collect()
    gc.disable()
    try:
        for _ in range(repeat):
            start = clock()
            call()
            times.append(clock() - start)
    finally:
        gc.enable()
    return times


def machine() -> str:
    """Return ``python X.Y.Z, <machine>, N CPUs`` for the head of a benchmark's output."""
    return f"python {platform.python_version()}, {platform.machine()}, {os.cpu_count()} CPUs"


def isolate_ros():
    """
    Keep this process's ROS on loopback, with a log folder and a domain of its own.

    Call it before rclpy is imported. The domain is claimed like the tests' when
    ROS_DOMAIN_ID is unset; return the claim's lock (keep it for the process's life) or
    None.
    """
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.pop("ROS_STATIC_PEERS", None)
    os.environ.setdefault("ROS_LOG_DIR", tempfile.mkdtemp(prefix="anchor_bench_roslog_"))
    if str(REPO) not in sys.path:
        sys.path.insert(0, str(REPO))
    from anchor_predictor.ros.demo import claim_domain
    if os.environ.get("ROS_DOMAIN_ID"):
        return None
    domain, lock = claim_domain()
    os.environ["ROS_DOMAIN_ID"] = str(domain)
    return lock
