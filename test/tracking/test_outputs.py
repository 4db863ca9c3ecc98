# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""The contents of the node's outputs (outputs.py), shared by the node and the replay."""

import pytest

from anchor_predictor.tracking import outputs
from anchor_predictor.model import load_parameters, predict
from anchor_predictor.parameter_files import default_params_path
from anchor_predictor.tracking import WARN, Request, Status

from ..fresh_imports import loaded_by
from ..helpers import REPO


def test_no_rclpy_or_rosbags_import():
    loaded = loaded_by("import anchor_predictor.tracking.outputs")
    assert isinstance(loaded, list) and not {"rclpy", "rosbags"} & set(loaded), loaded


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


def _absolute(topic: str, namespace: str) -> str:
    return topic if topic.startswith("/") else f"{namespace}/{topic}"


def test_the_replay_writes_exactly_the_outputs_with_their_qos(tmp_path):
    """
    Check that the replay writes exactly the outputs, with their QoS.

    The replay's output bag, its metadata.yaml read as plain YAML: exactly the topics
    of OUTPUTS (absolute), each with its type and one offered QoS profile of keep-last
    history with the depth, reliability and durability of OUTPUTS.
    """
    import yaml

    from anchor_predictor.cli import replay as replay_cli

    sample = REPO / "data" / "sample_installation" / "mcap"
    assert replay_cli.main([str(sample), "--out", str(tmp_path / "out")]) == 0
    info = yaml.safe_load((tmp_path / "out" / "metadata.yaml").read_text())
    topics = {t["topic_metadata"]["name"]: t["topic_metadata"]
              for t in info["rosbag2_bagfile_information"]["topics_with_message_count"]}
    want = {_absolute(t, ""): value for t, value in outputs.OUTPUTS.items()}
    assert set(topics) == set(want)
    for topic, (msgtype, spec) in want.items():
        meta = topics[topic]
        assert meta["type"] == msgtype, topic
        qos = meta["offered_qos_profiles"]
        if isinstance(qos, str):        # older rosbag2 metadata: a YAML string
            qos = yaml.safe_load(qos)
        (offered,) = qos
        history = (offered["history"], offered["depth"])
        assert history in (("keep_last", spec.depth), (1, spec.depth)), topic
        assert offered["reliability"] in (("reliable", 1) if spec.reliable
                                          else ("best_effort", 2)), topic
        assert offered["durability"] in (("transient_local", 1) if spec.transient_local
                                         else ("volatile", 2)), topic


def test_stamp_conversions_round_trip():
    from types import SimpleNamespace

    from anchor_predictor.stamps import split_ns, to_ns
    for ns in (0, 1, 999_999_999, 1_000_000_000, 1_700_000_000_123_456_789, -1):
        sec, nanosec = split_ns(ns)
        assert 0 <= nanosec < 1_000_000_000
        assert to_ns(SimpleNamespace(sec=sec, nanosec=nanosec)) == ns
