# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""The latency benchmark's pure parts: its fall, its stage breakdown, its profile summary."""

import importlib.util
import numpy as np
import pytest

from ..helpers import REPO

SCRIPT = REPO / "scripts" / "latency_analysis.py"
spec = importlib.util.spec_from_file_location("latency_analysis", SCRIPT)
analysis = importlib.util.module_from_spec(spec)
spec.loader.exec_module(analysis)


def test_the_benchmark_fall_is_consistent_height_falls_at_the_published_speed():
    """d(height)/dt = twist.linear.z at every sample (the node's gates see a real fall)."""
    drop = analysis.Drop(seconds=17.0)
    t = np.arange(0.0, 17.0, 0.005)
    heights, speeds = np.array([drop.state(ti) for ti in t]).T
    assert heights[-1] >= 30.0 - 1e-9    # still falling at the end of the run
    midpoint_speed = (speeds[1:] + speeds[:-1]) / 2     # exact for piecewise-linear speed
    assert np.diff(heights) / 0.005 == pytest.approx(midpoint_speed, abs=2.45 * 0.005)
    assert speeds.min() == -19.0 and np.all(np.diff(speeds) <= 0)


def test_stage_breakdown_takes_each_stage_from_its_edges():
    """A hand-made trace: each stage's p50 is the difference of its edges, in ms."""
    ms = 1_000_000
    trace = {"inputs": {}, "served": []}
    arrivals = []
    for i in range(5):
        stamp = 10**12 + i * 5 * ms
        trace["inputs"][str(stamp)] = (stamp + 1 * ms, stamp + 3 * ms)
        trace["served"].append((stamp, stamp + 4 * ms, stamp + 6 * ms, stamp + 7 * ms,
                                stamp + 9 * ms))
        arrivals.append((stamp, stamp + 8 * ms))
    arrivals.append((1, 2))     # a profile the trace does not know: left out
    out = analysis.stage_breakdown(trace, arrivals)
    assert out["stage_trace_profiles"] == 5
    expected = {"dds_in_and_executor": 1.0, "input_callbacks": 2.0, "worker_wait": 1.0,
                "prediction": 2.0, "profile_build_and_publish": 1.0, "dds_out": 1.0,
                "other_outputs": 2.0}
    for name, value in expected.items():
        assert out[f"trace_ms_{name}_p50"] == value
        assert out[f"trace_ms_{name}_p99"] == value


def test_profile_summary_counts_each_function_once_per_sample(tmp_path):
    """Collapsed stacks: busy = samples / wall samples; shares inclusive, loop frames out."""
    raw = tmp_path / "node.raw"
    raw.write_text(
        "thread (1): worker;loop (p.py:1);predict (m.py:3);rhs (m.py:9) 6\n"
        "thread (1): worker;loop (p.py:1);predict (m.py:4) 2\n"
        "thread (1): worker;loop (p.py:1);publish (r.py:7) 2\n"
        "thread (2): MainThread;spin (x.py:2);height (n.py:5) 1\n")
    out = analysis.profile_summary(raw, wall_samples=20)
    assert out["worker"]["busy"] == 0.5 and out["MainThread"]["busy"] == 0.05
    # predict appears on two lines (different lines of m.py): one function, 8 of 10.
    assert dict(map(tuple, out["worker"]["top"])) == {
        "predict (m.py)": 0.8, "rhs (m.py)": 0.6, "publish (r.py)": 0.2}
