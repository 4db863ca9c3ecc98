#!/usr/bin/env python3
# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
What benchmark_node_latency.py computes without ROS: its fall, the stage breakdown, the profile.

Pure (numpy only), so that test/scripts/test_latency_analysis.py checks it against hand-made
traces.
"""

from __future__ import annotations

import collections
from pathlib import Path

import numpy as np


class Drop:
    """
    The measured state of one free fall, consistent from sample to sample.

    Down at ``acceleration`` (m/s^2) to ``terminal`` speed (m/s), released high enough
    (m above the mudline) to be still falling after ``seconds``: the node's plausibility
    checks accept every sample, and every sample is a new state. (Until 2026-12-17 the
    fall restarted at 30 m every 4 s: each restart was a height jump the node refused,
    96 inputs in 5 s, and the profiles after it came up to 0.52 s late.)
    """

    def __init__(self, seconds: float, acceleration: float = 2.45, terminal: float = 19.0):
        self.acceleration, self.terminal = acceleration, terminal
        self.release = self.fallen(seconds) + 30.0

    def fallen(self, t: float) -> float:
        """Return the distance fallen after ``t`` s, in m."""
        t_terminal = self.terminal / self.acceleration
        if t < t_terminal:
            return 0.5 * self.acceleration * t * t
        return 0.5 * self.terminal * t_terminal + self.terminal * (t - t_terminal)

    def state(self, t: float) -> tuple[float, float]:
        """Return (height above the mudline in m, twist.linear.z in m/s) at ``t`` s."""
        return (max(self.release - self.fallen(t), 0.5),
                -min(self.acceleration * t, self.terminal))


STAGES = ("dds_in_and_executor", "input_callbacks", "worker_wait", "prediction",
          "profile_build_and_publish", "dds_out")


def stage_breakdown(trace: dict, arrivals: list[tuple[int, int]]) -> dict[str, float]:
    """
    Return p50 and p99 (ms) of each stage of the profiles received, from the node's trace.

    Stages, by the system clock at their edges: stamp to the first input callback's entry
    (DDS in, the executor's queue), the height and speed callbacks (tracker), their end
    to the worker's start on the request (wake-up, or the prediction before it finishing),
    the model call, building and publishing the profile, and its publish to its arrival
    here (DDS out, this process's executor). ``trace_ms_other_outputs``: path, depth and
    impact speed published after the profile (not in its latency; the worker's time).
    """
    inputs = {int(k): v for k, v in trace["inputs"].items()}
    served = {row[0]: row for row in trace["served"]}
    rows = []
    for stamp, arrived in arrivals:
        if stamp in served and stamp in inputs:
            entry, left = inputs[stamp]
            _, start, predicted, profile, outputs = served[stamp]
            rows.append((entry - stamp, left - entry, start - left, predicted - start,
                         profile - predicted, arrived - profile, outputs - profile))
    ms = np.array(rows, dtype=float).reshape(-1, len(STAGES) + 1) * 1e-6
    out = {"stage_trace_profiles": len(rows)}
    for i, name in enumerate(STAGES + ("other_outputs",)):
        if len(rows):
            out[f"trace_ms_{name}_p50"] = round(float(np.percentile(ms[:, i], 50)), 3)
            out[f"trace_ms_{name}_p99"] = round(float(np.percentile(ms[:, i], 99)), 3)
    return out


def profile_summary(raw: Path, wall_samples: int, top: int = 8) -> dict[str, dict]:
    """
    Return, per thread of the node, its share of the time and its top functions.

    From py-spy's collapsed stacks (``--format raw``: ``frame;frame;... count`` per line,
    only threads on the CPU or waiting for the GIL): ``busy`` is a thread's samples over
    ``wall_samples`` (rate x duration); a function's share counts the thread's samples
    with it anywhere on the stack (inclusive), by ``function (file)``, leaving out the
    frames under nearly all of them (the thread's loop and what calls it).
    """
    threads: dict[str, collections.Counter] = {}
    totals: collections.Counter = collections.Counter()
    for line in raw.read_text().splitlines():
        stack, _, count = line.rpartition(" ")
        frames = stack.split(";")
        thread = frames[0].split(":")[-1].strip()
        totals[thread] += int(count)
        names = {frame.split(":")[0] + ")" for frame in frames[1:]}
        threads.setdefault(thread, collections.Counter()).update(
            dict.fromkeys(names, int(count)))
    return {thread: {"busy": round(totals[thread] / wall_samples, 3),
                     "top": [[name, round(n / totals[thread], 3)]
                             for name, n in threads[thread].most_common()
                             if n < 0.95 * totals[thread]][:top]}
            for thread in totals}
