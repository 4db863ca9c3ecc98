#!/usr/bin/env python3
# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Stop latency of the anchor_predictor node and of ``anchor-replay --play --loop``.

Seconds from SIGINT/SIGTERM to exit, for a node that is up ("ready" logged) and for one
still loading rclpy, numpy and scipy; for the player, on SIGINT while it plays. Exit
status 1 if a stop of a node that is up takes 1 s or more, or one of the player 2 s or
more (the figures that ros/test_node.py and ros/test_replay_live.py only bound loosely, at 10 s,
so that they cannot flap on a loaded machine).

    .venv/bin/python scripts/benchmark_node_stop.py [--runs 5]

Runs the node as its console script, on loopback only, in a ROS domain of its own
(claimed like the demo's when ROS_DOMAIN_ID is unset).
"""

from __future__ import annotations

import argparse
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_common import REPO, isolate_ros

_LOCK = isolate_ros()   # before rclpy is imported
NODE = Path(sys.executable).parent / "anchor_predictor_node"


def stop_seconds(sig: int, when_up: bool, log: Path) -> tuple[float, int]:
    with log.open("w") as out:
        proc = subprocess.Popen([str(NODE), "--ros-args", "--params-file",
                                 str(REPO / "config" / "params.yaml")],
                                stdout=out, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + 60.0
        if when_up:
            while "ready:" not in log.read_text() and time.monotonic() < deadline:
                time.sleep(0.01)
            time.sleep(0.5)
        else:
            while time.monotonic() < deadline and proc.poll() is None:
                with open(f"/proc/{proc.pid}/maps") as maps:
                    if any("_rclpy_pybind11" in line for line in maps):
                        break
                time.sleep(0.001)
        started = time.monotonic()
        proc.send_signal(sig)
        code = proc.wait(30.0)
        return time.monotonic() - started, code


def player_stop_seconds() -> tuple[float, int]:
    proc = subprocess.Popen([str(NODE.parent / "anchor-replay"),
                             str(REPO / "data" / "sample_installation" / "mcap"), "--play",
                             "--loop", "--wait", "0"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    time.sleep(3.0)     # up and playing (a benchmark may assume; the test observes it)
    started = time.monotonic()
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=30.0)
    return time.monotonic() - started, proc.returncode


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    worst_up = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        for when_up in (True, False):
            for sig in (signal.SIGINT, signal.SIGTERM):
                results = [stop_seconds(sig, when_up, Path(tmp) / "node.log")
                           for _ in range(args.runs)]
                seconds = [s for s, _ in results]
                codes = sorted({c for _, c in results})
                print(f"{'up' if when_up else 'loading':8s} {sig.name:8s} stop: median "
                      f"{statistics.median(seconds):.3f} s, max {max(seconds):.3f} s, "
                      f"exit status {codes}")
                if when_up:
                    worst_up = max(worst_up, max(seconds))
        results = [player_stop_seconds() for _ in range(args.runs)]
        seconds = [s for s, _ in results]
        print(f"player   SIGINT   stop: median {statistics.median(seconds):.3f} s, max "
              f"{max(seconds):.3f} s, exit status {sorted({c for _, c in results})}")
    return 0 if worst_up < 1.0 and max(seconds) < 2.0 else 1


if __name__ == "__main__":
    sys.exit(main())
