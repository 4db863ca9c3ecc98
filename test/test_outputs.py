"""The contents of the node's outputs (outputs.py), shared by the node and the replay."""

import subprocess
import sys

import pytest

from anchor_predictor.tracking import outputs
from anchor_predictor.model import load_parameters, predict
from anchor_predictor.physics.parameters import default_params_path
from anchor_predictor.tracking import WARN, Request, Status


def test_no_rclpy_or_rosbags_import():
    code = ("import sys, anchor_predictor.tracking.outputs; print(sorted(m for m in sys.modules "
            "if m.split('.')[0] in ('rclpy', 'rosbags')))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"


def test_profile_contents_are_the_prediction_with_times_rounded_to_the_ns():
    params = load_parameters(default_params_path())
    prediction = predict(params, drop_height=10.0, speed=3.0)
    request = Request(1, params, 10.0, 3.0, 123_456_789, 123_456_789, None, "drop_height")
    contents = outputs.profile_contents(request, prediction, "mudline")
    assert (contents.stamp_ns, contents.frame_id, contents.joint_names) == \
        (123_456_789, "mudline", ["anchor_tip"])
    ref = prediction.profile
    assert contents.points() == [(d, u, a, round(t * 1_000_000_000)) for d, u, a, t in zip(
        ref.depth.tolist(), ref.speed.tolist(), ref.acceleration.tolist(),
        ref.time.tolist())]
    assert all(type(v) in (float, int) for v in contents.points()[0])
    assert outputs.scalar_results(prediction) == (prediction.final_depth,
                                                  prediction.impact_speed)


@pytest.mark.parametrize("full", [None, "/vessel/anchor_predictor"])
def test_status_fields(full):
    # Named as diagnostic_updater names its tasks: the full node name, namespace included.
    status = Status(WARN, "waiting for drop_height", (("resets", "0"),))
    fields = (outputs.status_fields(status) if full is None
              else outputs.status_fields(status, full))
    full = full or "/anchor_predictor"
    assert fields == (WARN, f"{full}: prediction", "waiting for drop_height", full,
                      [("resets", "0")])
    assert outputs.diagnostics_stamp_ns(-5) == 0


def test_output_topics_and_qos():
    assert list(outputs.OUTPUTS) == ["profile", "final_depth", "impact_speed",
                                     "predicted_path", "/diagnostics"]
    assert all(spec == outputs.LATCHED for _, spec in list(outputs.OUTPUTS.values())[:4])
    assert outputs.OUTPUTS["predicted_path"][0] == "nav_msgs/msg/Path"
    assert outputs.OUTPUTS["/diagnostics"][1] == outputs.QosSpec(True, False, 10)


def test_stamp_conversions_round_trip():
    from types import SimpleNamespace

    from anchor_predictor.stamps import split_ns, to_ns
    for ns in (0, 1, 999_999_999, 1_000_000_000, 1_700_000_000_123_456_789, -1):
        sec, nanosec = split_ns(ns)
        assert 0 <= nanosec < 1_000_000_000
        assert to_ns(SimpleNamespace(sec=sec, nanosec=nanosec)) == ns
