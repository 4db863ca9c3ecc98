# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Faults mid-drop over DDS (issue 36): a real node process, the test as its sensors.

Item 1: an altimeter that reads 0 in the soil and an IMU that falls silent for longer
than node.input_timeout during the penetration. The gap is made by the test side not
publishing speeds until the node clock has advanced past it, so it is at least that
long however loaded the machine: no wall-clock luck. The pure tracker:
tracking/test_faults.py; the offline replay: replay/test_faults.py.
"""

from __future__ import annotations

import time

from ..ros_harness import NodeProcess, Side, values_of

S = 1_000_000_000


def _node_and_side(tmp_path, name: str, *ros_args: str, **kwargs):
    proc = NodeProcess(tmp_path / f"{name}.log", "-r", f"__ns:=/{name}", *ros_args, **kwargs)
    side = Side(f"{name}_test", namespace=f"/{name}")
    return proc, side


def _stamp_ns(side: Side) -> int:
    return side.node.get_clock().now().nanoseconds


def _newest_with(side: Side, words: str):
    """Return the newest status received whose message has ``words``, or None."""
    return next((status for _, status in reversed(side.diagnostics)
                 if words in status.message), None)


def _level(status) -> int:
    return status.level[0] if isinstance(status.level, bytes) else int(status.level)


def test_a_zero_altimeter_and_a_speed_gap_in_the_soil_keep_the_last_prediction(tmp_path):
    # Statuses every 0.2 s: "predicting in the soil" holds from the first soil prediction
    # until the inputs go stale, 1 s after the last; at the default 1 s period (and its
    # burst budget of message changes) a loaded CI machine saw only the stale one.
    proc, side = _node_and_side(tmp_path, "zerogap", "-p", "node.diagnostic_period:=0.2",
                                input_timeout=1.0)
    try:
        # Hanging 30 m up, until the node has matched both sensors and answered.
        assert side.spin_until(lambda: side.depths, 30.0,
                               every=lambda: side.publish_state(30.0, 0.0)), \
            proc.output()[-2000:]
        # 3 s unheard (the gates' references too old to compare with: the fall itself
        # is not what this test sends), then the last echo 0.3 m above the mudline at
        # 20 m/s, then 20 m/s for 0.3 s: the tip is about 5.7 m into the clay.
        side.spin_for(3.0)
        side.publish_state(0.3, -20.0)
        start = _stamp_ns(side)

        def penetrating():
            side.publish_speed(-20.0)
            side.publish_height(0.0)
        side.spin_until(lambda: _stamp_ns(side) - start > 0.3 * S, 5.0, every=penetrating,
                        period=0.03)
        status = side.wait_status("predicting in the soil", timeout=20.0)
        assert status is not None, side.diagnostics[-1][1].message
        side.spin_for(0.3)              # the last soil predictions reach this side
        before_gap = side.depths[-1]
        in_soil = len(side.depths)
        # The IMU silent for 1.3 s of node clock (node.input_timeout = 1 s); the
        # altimeter goes on reading 0.
        gap_from = _stamp_ns(side)
        side.spin_until(lambda: _stamp_ns(side) - gap_from > 1.3 * S, 10.0,
                        every=lambda: side.publish_height(0.0), period=0.1)

        def resting():                  # the IMU back, slow (1 m/s), and zeros
            side.publish_speed(-1.0)
            side.publish_height(0.0)
        status = side.spin_until(lambda: _newest_with(side, "cannot restart the depth"),
                                 20.0, every=resting, period=0.05)
        # Before rule Z: "predicting in the soil" OK from a state restarted at the
        # mudline, final depth 0.5-2 m instead of the held one.
        assert status is not None, (side.depths[-3:], side.diagnostics[-1][1].message)
        assert _level(status) == 1 and "dead reckoning stopped (speed gap of 1." in \
            status.message
        # The status keeps saying so while the zeros and speeds come; nothing new.
        deadline = time.monotonic() + 1.0
        side.spin_until(lambda: time.monotonic() > deadline, 5.0, every=resting,
                        period=0.05)
        assert side.depths[in_soil:] == [] or set(side.depths[in_soil:]) == {before_gap}
        assert side.depths[-1] == before_gap > 5.0
        newest = side.diagnostics[-1][1]
        assert "cannot restart the depth" in newest.message
        assert float(values_of(newest)["state tip_depth (m)"]) > 3.0   # 0.3 s at 20 m/s
    finally:
        side.close()
        proc.stop()


def test_the_inputs_received_and_their_largest_gap_are_on_diagnostics(tmp_path):
    """
    Check that every input shows in a count on /diagnostics, and a pause as a gap (item 2).

    Before, /diagnostics had no count of the inputs received: a stalled sensor or node
    left no trace.
    """
    proc, side = _node_and_side(tmp_path, "counts")
    keys = [f"{topic} {what}" for topic in ("drop_height", "speed")
            for what in ("received", "accepted", "refused", "ignored")]
    try:
        assert side.spin_until(lambda: side.depths, 30.0,
                               every=lambda: side.publish_state(30.0, 0.0)), \
            proc.output()[-2000:]
        # Quiet until what was in flight has arrived and a periodic status shows it.
        side.spin_for(1.5)
        seen = len(side.diagnostics)
        assert side.spin_until(lambda: len(side.diagnostics) > seen, 10.0)
        base = values_of(side.diagnostics[-1][1])
        assert all(k in base for k in keys), sorted(base)
        count = {k: int(base[k]) for k in keys}

        def send(n):
            for _ in range(n):
                side.publish_state(30.0, 0.0)
                side.spin_for(0.05)
        send(20)
        side.spin_for(2.5)              # both sensors paused: a 2.5 s hole in the stamps
        send(20)
        side.publish_height(float("nan"))   # refused: not finite
        side.publish_speed(5.0)             # refused: upward beyond the tolerance
        for topic in ("drop_height", "speed"):
            count[f"{topic} received"] += 41
            count[f"{topic} accepted"] += 40
            count[f"{topic} refused"] += 1

        def shows_all(status):
            values = values_of(status)
            return all(values.get(k) == str(n) for k, n in count.items())
        status = side.wait_status("", timeout=20.0, check=shows_all)
        assert status is not None, ({k: values_of(side.diagnostics[-1][1]).get(k)
                                     for k in keys}, count)
        values = values_of(status)
        for topic in ("drop_height", "speed"):
            assert 2.5 <= float(values[f"{topic} largest stamp gap (s)"]) < 10.0
        assert 0.0 < float(values["drop_height period (s)"]) < 0.2
    finally:
        side.close()
        proc.stop()
