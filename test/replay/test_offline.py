# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Tests of anchor-replay offline on the sample recording.

anchor-replay offline: the sample recording, library equality for every state, output
bag readers, the node's message filling, CSV/plot (the robustness cases are in
replay/test_robustness.py).

No ROS graph here (the live --play tests are in ros/test_replay_live.py). The CLI runs
in-process through ``replay_cli.main`` so that a traceback would fail the test; one test
runs the console script itself.
"""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from anchor_predictor import bags

from anchor_predictor import replay
from anchor_predictor.cli import replay as replay_cli
from anchor_predictor.model import predict

from ..cli_run import run_main
from ..helpers import REPO

SAMPLE = REPO / "data" / "sample_installation"
STORAGES = ("sqlite3", "mcap")
OUTPUT_TOPICS = ("/profile", "/final_depth", "/impact_speed", "/diagnostics")


def run_cli(capsys, *args) -> tuple[int, str, str]:
    status = replay_cli.main([str(a) for a in args])
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err + captured.out
    return status, captured.out, captured.err


def read_all(path: Path, topics=None) -> list[tuple[bags.RawMessage, object]]:
    """
    Return the messages of ``topics`` (all when None) in bag order, deserialized.

    A test names the topics it reads: a /profile or /predicted_path message of some 300
    points takes milliseconds to deserialize with rosbags.
    """
    with bags.BagReader(path) as reader:
        return [(raw, bags.deserialize(raw)) for raw in reader.messages(topics)]


def stamp(header) -> int:
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


@pytest.fixture(scope="module")
def sample_soil():
    """Return the soil the sample's /soil message carries (dotted names)."""
    with bags.BagReader(SAMPLE / "mcap") as reader:
        raw = next(reader.messages(["/soil"]))
    return yaml.safe_load(bags.deserialize(raw).data)


@pytest.fixture(scope="module")
def cli_runs(tmp_path_factory):
    """
    Replay both sample storages once by the CLI into OUT bags of their storage.

    The mcap one also with --csv and --plot (the summary, CSV and plot tests read it):
    storage -> (the run's status and output, its folder: OUT is ``out``).
    """
    runs = {}
    root = tmp_path_factory.mktemp("replayed")
    for storage in STORAGES:
        folder = root / storage
        files = ["--csv", folder / "p.csv", "--plot", folder / "p.png"] \
            if storage == "mcap" else []
        proc = run_main(replay_cli.main, "anchor-replay",
                        [SAMPLE / storage, "--out", folder / "out", *files])
        assert "Traceback" not in proc.stderr + proc.stdout
        runs[storage] = proc, folder
    return runs


@pytest.fixture(scope="module")
def replayed(cli_runs):
    """Return both sample storages' OUT bags (the CLI's, of their storage)."""
    out = {}
    for storage, (proc, folder) in cli_runs.items():
        assert proc.returncode == 0, proc.stderr
        out[storage] = folder / "out"
    return out


@pytest.fixture(scope="module")
def replayed_outputs(replayed):
    """Return the OUTPUT_TOPICS messages of both replayed bags, read once (by storage)."""
    return {storage: read_all(path, OUTPUT_TOPICS) for storage, path in replayed.items()}


@pytest.fixture(scope="module")
def sample_run():
    """Return a getter of the sample replayed by the library (bundled config), once a storage."""
    made = {}

    def get(storage):
        if storage not in made:
            loaded, settings, _ = replay.load_config(None)
            made[storage] = replay.replay(SAMPLE / storage, loaded, settings)
        return made[storage]
    return get


# -- the bundled sample ----------------------------------------------------------------


def test_sample_recording_is_labelled_synthetic_small_and_the_same_in_both_storages():
    size = sum(p.stat().st_size for p in SAMPLE.rglob("*") if p.is_file())
    assert size < 2 * 1024 * 1024
    assert "Synthetic data" in (SAMPLE / "README.md").read_text()
    contents = {}
    for storage in STORAGES:
        with bags.BagReader(SAMPLE / storage) as reader:
            assert reader.storage == storage
            assert reader.custom_data["synthetic"] == "true"
            assert "drop simulator" in reader.custom_data["description"]
            assert {t: i.msgtype for t, i in reader.topics.items()} == bags.INPUT_TYPES
            contents[storage] = [(m.topic, m.timestamp, m.data) for m in reader.messages()]
    assert contents["sqlite3"] == contents["mcap"]
    assert 200 < len(contents["mcap"]) < 3000


def test_sample_recording_is_what_the_script_writes(tmp_path):
    """The script run in this process (its main, as ``python scripts/make_sample_bag.py``)."""
    spec = importlib.util.spec_from_file_location("make_sample_bag",
                                                  REPO / "scripts" / "make_sample_bag.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    result = run_main(script.main, "make_sample_bag.py", ["--out", tmp_path])
    assert result.returncode == 0, result.stderr
    for storage in STORAGES:
        fresh = [(m.topic, m.timestamp, m.data) for m, _ in read_all(tmp_path / storage)]
        bundled = [(m.topic, m.timestamp, m.data) for m, _ in read_all(SAMPLE / storage)]
        assert fresh == bundled, "the model changed? run scripts/make_sample_bag.py --force"
    assert (tmp_path / "README.md").read_text() == (SAMPLE / "README.md").read_text()


# -- library equality for every state --------------------------------------------------


def expected_states(inputs, times=None):
    """
    Return the states the README's rules give, derived here on their own.

    Input after input, not through the tracker: the newest height paired with the speed
    nearest to it in stamp (none yet: the height waits for the first one, as the bag has a
    /speed topic, issue 19 item 2; the sample's first speed shares its stamp), and, once a
    speed sample is newer than the newest height and the tip depth dead-reckoned from that
    height is below the mudline, the soil state (tip depth, the newest sample's speed). The
    dead reckoning: the trapezoidal rule over the stamps of the samples newer than the
    height, from the speed interpolated at the height's stamp. Rest: once the soil state has
    come with |vz| <= node.speed_noise (0.2 m/s) on every speed sample for node.rest_time
    (0.5 s of stamps), that state is held and no new state follows (no new height comes
    after it in the sample). Nothing is coalesced offline: each new state is one prediction.
    The sample has no gap and no zero range. ``times``, if given, gets the bag time of the
    input that made each state.
    """
    states, height, got, soil = [], None, [], False
    quiet_since, held = None, None
    for raw, m in inputs:
        if raw.topic == "/drop_height":
            height = (stamp(m.header), float(m.range))
        elif raw.topic == "/speed":
            got.append((stamp(m.header), max(-m.twist.linear.z, 0.0)))
            vz = m.twist.linear.z
        else:
            soil = True
        if height is None:
            continue
        t_h, h = height
        later = [(t, u) for t, u in got if t > t_h]
        state = None
        if later:
            before = [(t, u) for t, u in got if t <= t_h]
            (t1, u1) = later[0]
            if before:
                (tb, ub) = before[-1]
                u_h = ub + (t_h - tb) / (t1 - tb) * (u1 - ub)
            else:
                u_h = u1
            depth, t0, u0 = -h, t_h, u_h
            for t, u in later:
                depth += 0.5 * (u0 + u) * ((t - t0) / 1e9)
                t0, u0 = t, u
            if depth > 0.0:
                state = ("soil", t_h, later[-1][0], depth, later[-1][1], soil)
        if state is None:
            if not got:
                continue
            near = min(got, key=lambda s: abs(s[0] - t_h))
            state = ("altimeter", t_h, near and near[0], h, near[1] if near else 0.0, soil)
        if held is not None:
            continue
        if raw.topic == "/speed":
            if state[0] == "soil" and abs(vz) <= 0.2:
                quiet_since = got[-1][0] if quiet_since is None else quiet_since
                if got[-1][0] - quiet_since >= 0.5e9:
                    held = state
            else:
                quiet_since = None
        if not states or states[-1] != state:
            states.append(state)
            if times is not None:
                times.append(raw.timestamp)
    return states


@pytest.mark.parametrize("storage", STORAGES)
def test_every_input_state_gets_exactly_the_library_prediction(storage, replayed_outputs,
                                                               params, sample_soil):
    inputs = read_all(SAMPLE / storage)
    heights = {stamp(m.header) for raw, m in inputs if raw.topic == "/drop_height"}
    soil_time = next(raw.timestamp for raw, _ in inputs if raw.topic == "/soil")
    site = params.updated(sample_soil)
    outputs = replayed_outputs[storage]
    by_topic = {t: [(raw, m) for raw, m in outputs if raw.topic == t] for t in OUTPUT_TOPICS}
    profiles = by_topic["/profile"]
    states = expected_states(inputs)
    assert len(profiles) == len(by_topic["/final_depth"]) == len(states)
    # Every state in the soil is predicted: from the first below the mudline to the end.
    in_soil = [s for s in states if s[0] == "soil"]
    assert len(in_soil) > 40 and all(s[0] == "soil" for s in states[states.index(
        in_soil[0]):])
    # A prediction from the soil has no impact speed: nothing is published then.
    assert len(by_topic["/impact_speed"]) == len(states) - len(in_soil)
    impacts = iter(by_topic["/impact_speed"])
    input_times = {raw.timestamp for raw, _ in inputs}
    used_heights = set()
    for (raw, traj), (_, depth), (kind, h_stamp, s_stamp, start, u, soiled) in zip(
            profiles, by_topic["/final_depth"], states):
        assert raw.timestamp in input_times          # written when its input came in
        assert soiled == (raw.timestamp >= soil_time)
        used_heights.add(h_stamp)
        if kind == "soil":
            # Stamped with the speed sample's stamp; the profile starts in the soil.
            assert stamp(traj.header) == s_stamp
            expected = predict(site if soiled else params, tip_depth=start, speed=u)
            assert traj.points[0].positions[0] == start > 0.0
        else:
            # Stamped with the newest measurement used.
            assert stamp(traj.header) == max(h_stamp, s_stamp or 0)
            expected = predict(site if soiled else params, drop_height=start, speed=u)
            impact_raw, impact = next(impacts)
            assert impact_raw.timestamp == raw.timestamp
            assert impact.data == expected.impact_speed
        prof = expected.profile
        assert [p.positions[0] for p in traj.points] == prof.depth.tolist()
        assert [p.velocities[0] for p in traj.points] == prof.speed.tolist()
        assert [p.accelerations[0] for p in traj.points] == prof.acceleration.tolist()
        assert [p.time_from_start.sec * 10**9 + p.time_from_start.nanosec
                for p in traj.points] == [round(t * 1e9) for t in prof.time.tolist()]
        assert traj.joint_names == ["anchor_tip"] and traj.header.frame_id == "mudline"
        assert depth.data == expected.final_depth
    assert next(impacts, None) is None
    assert used_heights == heights
    # Statuses, stamped in bag time: the last one counts every prediction and, the
    # altimeter silent in the clay, says the anchor is at rest there, its final state
    # (dead-reckoned) held.
    diags = by_topic["/diagnostics"]
    assert diags and all(raw.timestamp == stamp(m.header) for raw, m in diags)
    last_raw, last_msg = diags[-1]
    last = last_msg.status[0]
    values = {kv.key: kv.value for kv in last.values}
    # (The last predictions may come after the last status: no change, no period due.)
    assert int(values["predictions_made"]) == sum(
        raw.timestamp <= last_raw.timestamp for raw, _ in profiles) > len(profiles) - 25
    assert values["requests_coalesced"] == "0"
    assert float(values["compute_time (ms)"]) > 0    # timed, as in the node
    assert last.level == 0 and last.message.startswith("at rest in the soil")
    assert values["state source"] == "dead reckoning" and values["at_rest"] == "true"
    assert int(values["rest stamp (ns)"]) == states[-1][2]
    assert values["impact_speed (m/s)"] == f"{by_topic['/impact_speed'][-1][1].data:.4f}"


def test_replay_api_records_match_the_output_bag(replayed_outputs, sample_run):
    run = sample_run("mcap")
    assert run.tracker.requests_coalesced == 0
    assert not run.rejected and not run.skipped and not run.broken
    profiles = [m for raw, m in replayed_outputs["mcap"] if raw.topic == "/profile"]
    assert [stamp(m.header) for m in profiles] == [r.request.stamp_ns for r in run.records]
    # The last prediction is from the tip at rest in the clay, dead-reckoned over the
    # 2.4 s of penetration and the 0.5 s (node.rest_time) it takes to find it at rest,
    # then held: near the simulated truth (the IMU's noise and drift integrated).
    with bags.BagReader(SAMPLE / "mcap") as reader:
        truth = float(reader.custom_data["truth_final_depth_m"])
    final = run.final
    assert final.request.in_soil and final.prediction.impact_speed is None
    assert final.prediction.final_depth == pytest.approx(final.request.tip_depth,
                                                         abs=1e-3)
    assert final.prediction.final_depth == pytest.approx(truth, abs=0.15)


# -- the output bag ---------------------------------------------------------------------


def test_no_band_topics_without_varied_parameters(replayed):
    """The bundled parameters vary none (uncertainty.parameters empty): no band topics."""
    assert replay.load_config(None)[0].uncertainty_parameters == ()
    with bags.BagReader(replayed["mcap"]) as reader:   # replay_cli.main(SAMPLE/mcap --out)
        assert "/profile_band" not in reader.topics


def test_mcap_output_is_read_by_mcap_ros2_support(replayed):
    from mcap.reader import make_reader
    from mcap_ros2.reader import read_ros2_messages

    compared = ("/profile", "/final_depth", "/impact_speed")
    with bags.BagReader(replayed["mcap"]) as reader:   # ours deserialized where compared
        ours = [(m.topic, m.timestamp, bags.deserialize(m) if m.topic in compared else None)
                for m in reader.messages()]
    files = list(replayed["mcap"].glob("*.mcap"))
    with open(files[0], "rb") as stream:   # every message listed, none decoded
        listed = [(c.topic, m.log_time) for _, c, m in make_reader(stream).iter_messages()]
    assert listed == [(t, n) for t, n, _ in ours]
    theirs = [(m.channel.topic, m.log_time_ns, m.ros_msg)
              for m in read_ros2_messages(str(files[0]), topics=compared)]
    ours = [m for m in ours if m[0] in compared]
    assert [(t, n) for t, n, _ in theirs] == [(t, n) for t, n, _ in ours]
    for (topic, _, a), (_, _, b) in zip(theirs, ours):
        if topic == "/profile":
            assert [p.positions[0] for p in a.points] == [p.positions[0] for p in b.points]
            assert a.header.stamp.nanosec == b.header.stamp.nanosec
        elif topic in ("/final_depth", "/impact_speed"):
            assert a.data == b.data


# -- summary, CSV, plot, the console script ----------------------------------------------


_QUANTITY = re.compile(r"(-?\d+(?:\.\d+)?) (m/s|m|s)\b")


def quantities(line: str) -> list[tuple[float, str]]:
    """Return the (value, unit) pairs of a summary line, in order."""
    return [(float(v), unit) for v, unit in _QUANTITY.findall(line)]


def summary_sections(out: str) -> dict[str, list[str]]:
    """
    Return the summary's lines by what they are about.

    Loose keys, not the wording: a prediction is a header line with its state and an
    indented line with its result.
    """
    keys = {"inputs": "inputs", "predictions": "predictions", "final prediction": "final",
            "above the mudline": "above", "after impact": "measured"}
    sections, current = {}, None
    for line in out.splitlines():
        if line.startswith(" ") and current is not None:
            sections[current].append(line)
            continue
        current = next((key for words, key in keys.items() if words in line), None)
        if current is not None:
            sections.setdefault(current, []).append(line)
    return sections


@pytest.fixture(scope="module")
def summarised(cli_runs):
    """Return the mcap CLI run (with --csv and --plot): (status, stdout, folder of the files)."""
    proc, folder = cli_runs["mcap"]
    return proc.returncode, proc.stdout, folder


def speed_depth_table(folder: Path) -> np.ndarray:
    soil = (folder / "p_speed_depth.csv").read_text().splitlines()
    assert soil[0] == "bag_time_s,depth_m,measured_speed_m_s,predicted_speed_m_s"
    return np.array([[float(v) for v in line.split(",")] for line in soil[1:]])


def test_summary_numbers_are_the_input_bags_and_the_librarys(summarised, replayed_outputs,
                                                             params, sample_soil):
    """
    Check the summary's numbers and structure against independent truth.

    The truth: the input bag's counts and stamps, the states this file derives from the
    inputs itself (expected_states), the library's prediction from those states, and the
    output bag; a rewording does not fail it, a wrong number does.
    """
    status, out, folder = summarised
    assert status == 0
    inputs = read_all(SAMPLE / "mcap")
    start_ns = min(raw.timestamp for raw, _ in inputs)
    sections = summary_sections(out)
    assert {"inputs", "predictions", "final", "above", "measured"} <= set(sections), out
    # Inputs read: the total and one count per input topic, as the bag holds them.
    (line,) = sections["inputs"]
    per_topic = {t: int(n) for t, n in re.findall(r"(/\w+) (\d+)", line)}
    counts = {}
    for raw, _ in inputs:
        counts[raw.topic] = counts.get(raw.topic, 0) + 1
    assert per_topic == counts and int(re.search(r"\d+", line)[0]) == len(inputs)
    # Predictions: as many as the output bag has final depths (one per state).
    final_depths = [m.data for raw, m in replayed_outputs["mcap"]
                    if raw.topic == "/final_depth"]
    states = expected_states(inputs)
    (line,) = sections["predictions"]
    assert int(re.search(r"\d+", line)[0]) == len(final_depths) == len(states)
    site = params.updated(sample_soil)

    # The final prediction: from the last state, dead-reckoned in the clay.
    head, result = sections["final"]
    kind, _, s_stamp, depth, u, _ = states[-1]
    assert kind == "soil"
    (t, ts), (tip, tm), (speed, us) = quantities(head)
    assert (ts, tm, us) == ("s", "m", "m/s")
    assert t == pytest.approx((s_stamp - start_ns) / 1e9, abs=5e-4)
    assert tip == pytest.approx(depth, abs=5e-4) and speed == pytest.approx(u, abs=5e-4)
    expected = predict(site, tip_depth=depth, speed=u)
    (final, fm), (rest, rs) = quantities(result)
    assert (fm, rs) == ("m", "s")
    assert final == pytest.approx(expected.final_depth, abs=5e-4) == final_depths[-1]
    assert rest == pytest.approx(expected.time_to_rest, abs=5e-4)

    # The last prediction above the mudline: the last altimeter state, earlier.
    head, result = sections["above"]
    kind, h_stamp, s_stamp, height, u, soiled = [s for s in states
                                                 if s[0] == "altimeter"][-1]
    assert soiled
    (t_above, _), (h, hm), (speed, _) = quantities(head)
    assert hm == "m" and t_above < t
    assert t_above == pytest.approx((max(h_stamp, s_stamp) - start_ns) / 1e9, abs=5e-4)
    assert h == pytest.approx(height, abs=5e-4) and speed == pytest.approx(u, abs=5e-4)
    expected = predict(site, drop_height=height, speed=u)
    got = quantities(result)
    assert [unit for _, unit in got] == ["m", "m/s", "s", "s"]
    want = (expected.final_depth, expected.impact_speed, expected.time_to_impact,
            expected.time_to_rest)
    for (value, _), truth in zip(got, want):
        assert value == pytest.approx(truth, abs=5e-4), (got, want)
    # The measured-after-impact line: its sample count and rest depth are the
    # speed-depth file's.
    table = speed_depth_table(folder)
    (line,) = sections["measured"]
    assert int(re.search(r"\d+", line)[0]) == len(table)
    assert quantities(line)[-1] == (pytest.approx(table[-1, 1], abs=5e-3), "m")


def test_predictions_csv_has_one_row_per_state(summarised):
    status, _, folder = summarised
    assert status == 0
    rows = (folder / "p.csv").read_text().splitlines()
    assert rows[0].split(",") == list(replay.PREDICTION_COLUMNS)
    assert len(rows) == 1 + 135     # 136 before the first height waited (issue 19)
    table = [dict(zip(replay.PREDICTION_COLUMNS, row.split(","))) for row in rows[1:]]
    soil_rows = [r for r in table if r["source"] == "dead reckoning"]
    assert len(soil_rows) == 56 and soil_rows == table[-56:]
    assert all(r["drop_height_m"] == r["impact_speed_m_s"] == r["time_to_impact_s"] == ""
               and float(r["tip_depth_m"]) > 0 for r in soil_rows)
    assert all(r["tip_depth_m"] == "" and float(r["impact_speed_m_s"]) > 0
               for r in table[:-56])


def test_speed_depth_csv_follows_the_prediction_to_rest(summarised):
    status, _, folder = summarised
    assert status == 0
    table = speed_depth_table(folder)
    assert len(table) > 30
    assert np.all(np.diff(table[:, 1]) > 0)            # deeper with time, to rest
    # Truth = model: the measured speed follows the prediction to within the noise.
    assert np.median(np.abs(table[:, 2] - table[:, 3])) < 0.3


def test_plot_is_a_png(summarised):
    status, _, folder = summarised
    assert status == 0
    png = (folder / "p.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 50_000


def test_console_script_runs(tmp_path):
    script = Path(sys.executable).parent / "anchor-replay"
    result = subprocess.run([str(script), str(SAMPLE / "sqlite3"), "--out",
                             str(tmp_path / "o")], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "predictions written: 135" in result.stdout
    assert (tmp_path / "o" / "metadata.yaml").is_file()


def test_speed_depth_series_is_the_trackers_dead_reckoning(sample_run):
    """
    Check that the speed-depth series is the tracker's dead reckoning.

    The replay's measured speed against depth is integrated by the tracker's own rule
    (tracking.dead_reckon): its depths in the clay are the in-soil states predicted
    from, exactly, up to the rest.
    """
    run = sample_run("mcap")
    series = replay.soil_series(run)
    soil = [r.request for r in run.records if r.request.in_soil]
    depths = [d for d in series.depth_m if d > 0.0]
    assert len(depths) > 30
    assert depths == [r.tip_depth for r in soil[:len(depths)]]
    assert list(series.measured_speed_m_s[-len(depths):]) == [r.speed for r in
                                                              soil[:len(depths)]]
