# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Faults mid-drop in an offline replay (issue 36 item 1).

The bundled sample recording made into what an integrator with a zero-reporting
altimeter records: the altimeter sends 0 at its rate from the last echo on, and the IMU
is silent for 1.2 s from 0.4 s after the impact (longer than node.input_timeout).
Replayed with ``anchor_predictor.replay.replay``, as ``anchor-replay`` does.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from anchor_predictor import bags
from anchor_predictor import replay
from anchor_predictor.bags.messages import header_message
from anchor_predictor.sim import drop as drop_simulation
from anchor_predictor.tracking import WARN

from .test_offline import SAMPLE, stamp

S = 1_000_000_000
GAP_START_S, GAP_S = 0.4, 1.2


def zero_altimeter_with_speed_gap(target: Path, gap: bool = True) -> dict:
    """
    Write the sample recording with a zero-reporting altimeter (and the IMU gap) to ``target``.

    Returns the truth of the sample's metadata (final depth m, impact stamp ns).
    """
    with bags.BagReader(SAMPLE / "mcap") as reader:
        messages = list(reader.messages())
        topics = dict(reader.topics)
        truth = {"final_depth": float(reader.custom_data["truth_final_depth_m"]),
                 "impact_ns": int(reader.custom_data["truth_impact_ns"])}
    decoded = [(raw, bags.deserialize(raw)) for raw in messages]
    heights = [(stamp(m.header), raw.timestamp - stamp(m.header), m)
               for raw, m in decoded if raw.topic == "/drop_height"]
    last_stamp, latency, last = heights[-1]
    assert last_stamp < truth["impact_ns"] and last.range > 0     # the last echo
    gap_from = truth["impact_ns"] + round(GAP_START_S * S)
    rows = [(raw.timestamp, raw.topic, raw.data) for raw, m in decoded
            if not (gap and raw.topic == "/speed"
                    and gap_from <= stamp(m.header) < gap_from + round(GAP_S * S))]
    Range = bags.typestore().types["sensor_msgs/msg/Range"]
    period = heights[-1][0] - heights[-2][0]     # the altimeter's own rate (10 Hz)
    t = last_stamp + period
    while t + latency <= messages[-1].timestamp:
        zero = Range(header=header_message(t, last.header.frame_id),
                     radiation_type=last.radiation_type, field_of_view=last.field_of_view,
                     min_range=last.min_range, max_range=last.max_range, range=0.0,
                     variance=0.0)
        rows.append((t + latency, "/drop_height", bags.serialize(zero, Range.__msgtype__)))
        t += period
    with bags.BagWriter(target, storage="mcap") as writer:
        for topic, info in topics.items():
            writer.add_topic(topic, info.msgtype, info.offered_qos)
        for bag_time, topic, data in sorted(rows, key=lambda r: r[0]):
            writer.write_raw(topic, bag_time, data)
    return truth


@pytest.fixture(scope="module")
def config():
    return replay.load_config(None)[:2]


def test_zero_altimeter_and_a_speed_gap_hold_the_last_good_prediction_with_warn(tmp_path,
                                                                                config):
    """
    Check the replay of a zero altimeter with an IMU gap in the soil (issue 36 item 1).

    Before rule Z the first 0 after the gap restarted the depth at the mudline: 25.68 m
    for 39.38 m, status OK "at rest in the soil". Without the gap the 0 readings change
    nothing: the sample's own answer.
    """
    truth = zero_altimeter_with_speed_gap(tmp_path / "zero", gap=False)
    run = replay.replay(tmp_path / "zero", *config)
    assert not run.rejected and not run.skipped
    assert run.final.prediction.final_depth == pytest.approx(truth["final_depth"], abs=0.15)
    assert run.tracker.status(run.end_ns).message.startswith("at rest in the soil")
    run_without = run.final.prediction.final_depth
    zero_altimeter_with_speed_gap(tmp_path / "gap")
    run = replay.replay(tmp_path / "gap", *config)
    assert not run.rejected and not run.skipped
    final = run.final
    # Ends within 1 m of the truth, from the last state before the gap, held since.
    assert final.prediction.final_depth == pytest.approx(truth["final_depth"], abs=1.0)
    assert final.request.in_soil
    assert final.request.stamp_ns < truth["impact_ns"] + round(GAP_START_S * S)
    status = run.tracker.status(run.end_ns)
    assert status.level == WARN
    assert status.message.startswith("dead reckoning stopped (speed gap of 1.2")
    assert "cannot restart the depth" in status.message
    # ... and the held prediction is nearly the one without the gap.
    assert final.prediction.final_depth == pytest.approx(run_without, abs=1.0)


def test_the_zero_altimeter_of_the_simulator_replays_alike(tmp_path, config):
    """The simulator's own zero altimeter (after_impact="zero") with the gap, as a bag."""
    params = config[0]
    drop = drop_simulation.simulate_drop(params, 30.0, seed=2, after_impact="zero",
                                         start_ns=1_700_000_000 * S)
    from ..tracking.test_faults import with_speed_gap
    bags.write_simulated_drop(with_speed_gap(drop), tmp_path / "sim")
    run = replay.replay(tmp_path / "sim", *config)
    assert run.final.prediction.final_depth == pytest.approx(drop.final_depth, abs=1.0)
    assert run.tracker.status(run.end_ns).level == WARN
