# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Offline replay with the band (issue 11).

The output bag carries /final_depth_p10/p50/p90 and /profile_band as the node fills them,
at the bag times of their states, and the plot shows the band.
"""

import pytest

from anchor_predictor import bags, replay
from anchor_predictor.cli import replay as replay_cli
from anchor_predictor.model import predict_band
from anchor_predictor.replay.offline import BAND_PERIOD_S
from anchor_predictor.stamps import NS_PER_S

from ..cli_run import run_main
from ..helpers import params_file_with
from .test_offline import SAMPLE, expected_states, read_all, stamp

UNCERTAINTY = ("    uncertainty:\n"
               "      parameters: [soil.strength_gradient, soil.rate_parameter]\n"
               "      cov: [0.2, 0.3]\n      samples: 512\n")


@pytest.fixture(scope="module")
def band_params(tmp_path_factory):
    return params_file_with(tmp_path_factory, "replay_band", UNCERTAINTY)


@pytest.fixture(scope="module")
def replayed(tmp_path_factory, band_params):
    """Replay the sample once by the CLI with the band; its output bag (replay.png beside)."""
    folder = tmp_path_factory.mktemp("replay_band_out")
    proc = run_main(replay_cli.main, "anchor-replay",
                    [SAMPLE / "mcap", "--out", folder / "out", "--params-file", band_params,
                     "--plot", folder / "replay.png"])
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr + proc.stdout
    return folder / "out"


BAND_TOPICS = ("/final_depth_p10", "/final_depth_p50", "/final_depth_p90", "/profile_band")


@pytest.fixture(scope="module")
def band_messages(replayed):
    """Return the band topics of the output bag, read once: topic -> [(bag time, message)]."""
    by_topic = {}
    for raw, msg in read_all(replayed, BAND_TOPICS):
        by_topic.setdefault(raw.topic, []).append((raw.timestamp, msg))
    return by_topic


@pytest.fixture(scope="module")
def band_run(band_params):
    """Return the sample replayed once by the library with the band (replay.replay)."""
    loaded, settings, _ = replay.load_config(band_params)
    return replay.replay(SAMPLE / "mcap", loaded, settings), settings


def expected_band_times(inputs) -> tuple[list[int], list[tuple]]:
    """
    Return the bag times the bands are due at, from the input bag alone, and their states.

    The documented rule (docs/uncertainty.md) applied to the states test_replay derives
    from the input bag on its own (expected_states): a band at the first state's input,
    then at each state's input at least 0.5 s of bag time after the last band's, and at
    the final state's if it has none yet.
    """
    times: list[int] = []
    states = expected_states(inputs, times)
    due, made = [], []
    for t, state in zip(times, states):
        if not due or t - due[-1] >= 500_000_000:
            due.append(t)
            made.append(state)
    if made[-1] is not states[-1]:
        due.append(times[-1])
        made.append(states[-1])
    return due, made


def test_band_bag_times_are_those_of_the_input_bag(band_messages):
    """
    Check the band topics' bag times against the input bag's, not the replay's own.

    Each band message is written at the bag time of the input whose state it is, as
    the rule gives from the input bag's times alone; stamped with that state's newest
    measurement.
    """
    due, states = expected_band_times(read_all(SAMPLE / "mcap"))
    assert len(due) >= 3
    by_topic = band_messages
    for topic in BAND_TOPICS:
        assert [t for t, _ in by_topic[topic]] == due, topic
    for (_, profile), state in zip(by_topic["/profile_band"], states):
        kind, h_stamp, s_stamp = state[:3]
        want = s_stamp if kind == "soil" else max(h_stamp, s_stamp or 0)
        assert stamp(profile.header) == want


def test_band_topics_in_the_output_bag(replayed, band_messages, band_run):
    run, _ = band_run
    assert len(run.bands) >= 2
    times = [t for t, _, _ in run.bands]
    assert all(b - a >= BAND_PERIOD_S * NS_PER_S for a, b in zip(times[:-2], times[1:-1]))
    # The final prediction's state has a band (the last one).
    assert run.bands[-1][1] is run.final.request
    by_topic = band_messages
    for topic in BAND_TOPICS:
        assert [t for t, _ in by_topic[topic]] == times
    for (t, request, done), (_, p50), (_, profile) in zip(
            run.bands, by_topic["/final_depth_p50"], by_topic["/profile_band"]):
        band = done.band
        assert p50.data == band.final_depth_p50
        assert stamp(profile.header) == request.stamp_ns
        assert profile.joint_names == ["anchor_tip_p10", "anchor_tip_p50",
                                       "anchor_tip_p90"]
        assert [list(p.positions) for p in profile.points] == [[d] * 3 for d in
                                                               band.depth_grid]
        assert [list(p.velocities) for p in profile.points] == [
            [a, b, c] for a, b, c in zip(band.speed_p10, band.speed_p50, band.speed_p90)]
    final = run.final.request
    expected = predict_band(final.params, tip_depth=final.tip_depth, speed=final.speed)
    assert by_topic["/final_depth_p90"][-1][1].data == expected.final_depth_p90
    with bags.BagReader(replayed) as reader:
        assert reader.topics["/profile_band"].msgtype == \
            "trajectory_msgs/msg/JointTrajectory"


def test_plot_shows_the_band(replayed):
    """The plot of the replay with the band (made with the output bag, by the fixture)."""
    png = replayed.parent / "replay.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
