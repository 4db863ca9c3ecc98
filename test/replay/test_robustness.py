# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Tests of anchor-replay offline on bags that are not as they should be.

Topics missing, renamed, extra or of the wrong type, corrupt, invalid or rewound
readings, truncated or garbage bags, an existing OUT, bad parameter files and usage,
outputs that cannot be written: each variant of a short simulated installation (the
``small_bag``) replayed in this process through ``replay_cli.main``. The sample recording's
replay and its outputs are in replay/test_offline.py.
"""

from __future__ import annotations

import functools
import shutil
from pathlib import Path

import pytest

from anchor_predictor import bags

from anchor_predictor.sim import drop as drop_simulation

from anchor_predictor import replay
from anchor_predictor.cli import replay as replay_cli
from anchor_predictor.model import predict

from .test_offline import SAMPLE, STORAGES, read_all, run_cli


def make_drop(params, **kwargs):
    settings = dict(drop_height=12.0, hang_time=1.0, rest_time=0.5, soil_time=0.2,
                    imu_offset=0.047, start_ns=1_700_000_000_000_000_000, seed=3)
    settings.update(kwargs)
    return drop_simulation.simulate_drop(params, **settings)


@pytest.fixture(scope="module")
def small_bag(params, tmp_path_factory):
    """Return a short simulated installation in sqlite3, for the robustness variants."""
    path = tmp_path_factory.mktemp("small") / "bag"
    bags.write_simulated_drop(make_drop(params), path)
    return path


@pytest.fixture(scope="module")
def small_direct(small_bag):
    """Return the small bag replayed by the library (bundled config), the variants' reference."""
    return replay.replay(small_bag, *replay.load_config(None)[:2])


@functools.lru_cache(maxsize=4)
def recorded(path: Path) -> tuple[tuple[bags.RawMessage, ...], dict]:
    """Return a bag's raw messages and its topics, read once (the variants' source)."""
    with bags.BagReader(path) as reader:
        return tuple(reader.messages()), dict(reader.topics)


def rewrite(source: Path, target: Path, *, drop=(), rename=None, add=(), edit=None,
            storage="sqlite3") -> Path:
    """
    Copy a bag with topics left out, renamed, added or edited.

    Copy a bag, leaving out topics in ``drop``, renaming per ``rename``, with extra
    ``add`` = [(topic, msgtype, msgdef or None, [(bag_time, bytes)])] and ``edit``(raw)
    returning replacement bytes (or None to keep).
    """
    rename = rename or {}
    messages, topics = recorded(source)
    ts = bags.typestore()
    with bags.BagWriter(target, storage=storage) as writer:
        for topic, info in topics.items():
            if topic not in drop:
                writer.add_topic(rename.get(topic, topic), info.msgtype, info.offered_qos)
        for topic, msgtype, msgdef, _ in add:
            if msgdef is None:
                writer.add_topic(topic, msgtype)
            else:   # a type rosbags does not know, as a recorder of custom messages has
                conn = writer._writer.add_connection(topic, msgtype, msgdef=msgdef,
                                                     rihs01="RIHS01_" + "0" * 64)
                writer._connections[topic] = conn
                writer.counts[topic] = 0
        rows = [(raw.timestamp, rename.get(raw.topic, raw.topic),
                 (edit(raw) if edit else None) or raw.data)
                for raw in messages if raw.topic not in drop]
        rows += [(t, topic, data) for topic, _, _, msgs in add for t, data in msgs]
        for t, topic, data in sorted(rows, key=lambda r: r[0]):
            writer.write_raw(topic, t, data)
    assert ts is bags.typestore()
    return target


# -- robustness --------------------------------------------------------------------------


def test_existing_out_is_not_overwritten_without_force(small_bag, tmp_path, capsys):
    out = tmp_path / "o"
    assert run_cli(capsys, small_bag, "--out", out)[0] == 0    # a sqlite3 bag
    before = (out / "metadata.yaml").read_bytes()
    status, _, err = run_cli(capsys, small_bag, "--out", out)
    assert status == 2 and "exists already; pass --force" in err
    assert (out / "metadata.yaml").read_bytes() == before
    status, _, err = run_cli(capsys, SAMPLE / "mcap", "--out", out, "--force")
    assert status == 0
    assert list(out.glob("*.mcap")) and not list(out.glob("*.db3"))
    folder = tmp_path / "notes"
    folder.mkdir()
    (folder / "keep.txt").write_text("mine")
    status, _, err = run_cli(capsys, SAMPLE / "mcap", "--out", folder, "--force")
    assert status == 2 and "not a rosbag2 bag directory" in err
    assert (folder / "keep.txt").read_text() == "mine"
    assert {p.name for p in tmp_path.iterdir()} == {"o", "notes"}   # no temporary left


def test_bag_without_speed_and_soil_predicts_hanging_at_rest(small_bag, tmp_path, capsys,
                                                             params):
    bag = rewrite(small_bag, tmp_path / "heights_only", drop=("/speed", "/soil"))
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "o")
    assert status == 0
    assert "warning: no /speed topic in the bag: the anchor is taken to hang at rest" in err
    assert "warning: no /soil topic" in err
    heights = [m for raw, m in read_all(bag)]
    finals = [m.data for raw, m in read_all(tmp_path / "o", ["/final_depth"])]
    assert finals == [predict(params, drop_height=float(m.range)).final_depth
                      for m in heights]


def test_bag_without_heights_is_a_clear_error(small_bag, tmp_path, capsys):
    bag = rewrite(small_bag, tmp_path / "no_heights", drop=("/drop_height",))
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "o")
    assert status == 2
    assert "no /drop_height topic, nothing to predict from" in err
    assert "/speed (geometry_msgs/msg/TwistStamped)" in err and "--remap" in err
    assert not (tmp_path / "o").exists()


def test_unknown_extra_topics_are_ignored_with_a_note(small_bag, small_direct, tmp_path, capsys):
    log = bags.typestore().types["std_msgs/msg/String"](data="hello")
    bag = rewrite(small_bag, tmp_path / "extra", add=[
        ("/rosout_text", "std_msgs/msg/String", None,
         [(1_700_000_000_100_000_000, bags.serialize(log, "std_msgs/msg/String"))]),
        ("/sonar", "acme_msgs/msg/Ping", "uint32 strength\n",
         [(1_700_000_000_200_000_000, b"\x00\x01\x00\x00\x07\x00\x00\x00")])])
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "o")
    assert status == 0
    assert "ignored topics (not node inputs): /rosout_text, /sonar" in err
    reference = small_direct
    assert f"predictions written: {len(reference.predictions)}" in out


def test_unexpected_type_on_an_input_topic_is_skipped_by_name(small_bag, tmp_path, capsys):
    twist = bags.typestore().types["geometry_msgs/msg/Twist"]
    vec = bags.typestore().types["geometry_msgs/msg/Vector3"]
    data = bags.serialize(twist(linear=vec(x=0.0, y=0.0, z=-1.0),
                                angular=vec(x=0.0, y=0.0, z=0.0)), "geometry_msgs/msg/Twist")
    bag = rewrite(small_bag, tmp_path / "wrong", drop=("/speed",),
                  add=[("/speed", "geometry_msgs/msg/Twist", None,
                        [(1_700_000_000_500_000_000 + k, data) for k in range(3)])])
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "o")
    assert status == 0
    assert "/speed has type geometry_msgs/msg/Twist, not geometry_msgs/msg/TwistStamped" in err
    assert "skipped messages: 3" in out
    assert "/speed message #0: type geometry_msgs/msg/Twist, expected " \
           "geometry_msgs/msg/TwistStamped" in out


def test_mixed_types_on_one_topic_name_each_bad_message(small_bag, tmp_path, capsys):
    f64 = bags.typestore().types["std_msgs/msg/Float64"](data=3.0)
    bag = rewrite(small_bag, tmp_path / "mixed", add=[
        ("/drop_height", "std_msgs/msg/Float64", None,
         [(1_700_000_000_550_000_000, bags.serialize(f64, "std_msgs/msg/Float64"))])])
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "o")
    assert status == 0
    assert "/drop_height message #6: type std_msgs/msg/Float64, expected " \
           "sensor_msgs/msg/Range" in out


def test_wrong_type_recorded_first_on_an_input_topic(small_bag, small_direct, tmp_path, capsys):
    """Check that a Range connection that comes second still gives the node's input."""
    f64 = bags.typestore().types["std_msgs/msg/Float64"](data=3.0)
    messages, _ = recorded(small_bag)
    bag = tmp_path / "float_first"
    with bags.BagWriter(bag) as writer:
        writer.add_topic("/drop_height", "std_msgs/msg/Float64")
        for topic, msgtype in bags.INPUT_TYPES.items():
            if topic == "/drop_height":
                conn = writer._writer.add_connection(topic, msgtype,
                                                     typestore=bags.typestore())
                writer._connections["/drop_height range"] = conn
                writer.counts["/drop_height range"] = 0
            else:
                writer.add_topic(topic, msgtype)
        writer.write("/drop_height", messages[0].timestamp - 1, f64)
        for raw in messages:
            name = "/drop_height range" if raw.topic == "/drop_height" else raw.topic
            writer.write_raw(name, raw.timestamp, raw.data)
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "o")
    assert status == 0
    assert "/drop_height message #0: type std_msgs/msg/Float64, expected " \
           "sensor_msgs/msg/Range" in out
    direct = small_direct
    finals = [m.data for raw, m in read_all(tmp_path / "o", ["/final_depth"])]
    assert finals == [r.prediction.final_depth for r in direct.predictions]


def test_corrupt_message_is_named_and_skipped(small_bag, tmp_path, capsys):
    def garble(raw):
        return b"\x00\x01\x00\x00\xff" if raw.topic == "/speed" and raw.index == 5 else None

    bag = rewrite(small_bag, tmp_path / "garbled", edit=garble)
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "o")
    assert status == 0
    assert "skipped messages: 1" in out
    # Named once, then why.
    assert "\n  /speed message #5: cannot be deserialized as geometry_msgs/msg/TwistStamped (" \
        in out
    assert out.count("/speed message #5") == 1, out


def test_invalid_readings_are_rejected_with_reasons(small_bag, tmp_path, capsys):
    types = bags.typestore().types

    def spoil(raw):
        msg = bags.deserialize(raw)
        if raw.topic == "/drop_height" and raw.index in (3, 4):
            msg.range = float("nan") if raw.index == 3 else -2.0
        elif raw.topic == "/speed" and raw.index == 7:
            msg.twist.linear.z = 5.0
        elif raw.topic == "/soil":
            msg = types["std_msgs/msg/String"](data="soil.density: heavy")
        else:
            return None
        return bags.serialize(msg, raw.msgtype)

    bag = rewrite(small_bag, tmp_path / "spoiled", edit=spoil)
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "o")
    assert status == 0
    assert "rejected inputs: 4" in out
    assert "/drop_height message #3: range = nan m: must be finite" in out
    assert "/drop_height message #4: range = -2.0 m: must be >= 0" in out
    assert "/speed message #7: twist.linear.z = 5.0 m/s: upward faster than" in out
    assert "/soil message #0: soil.density = 'heavy'" in out
    diags = [m for raw, m in read_all(tmp_path / "o", ["/diagnostics"])]
    assert any(d.status[0].level == 1 and "rejected" in d.status[0].message for d in diags)


def test_bag_without_metadata_is_read_from_its_storage_file(small_bag, small_direct, tmp_path,
                                                            capsys):
    bag = tmp_path / "interrupted"
    shutil.copytree(small_bag, bag)
    (bag / "metadata.yaml").unlink()
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "o")
    assert status == 0
    assert "no metadata.yaml (recording interrupted?): read bag.db3 directly" in err
    finals = [m.data for raw, m in read_all(tmp_path / "o", ["/final_depth"])]
    direct = small_direct
    assert finals == [r.prediction.final_depth for r in direct.predictions]


@pytest.mark.parametrize("storage", STORAGES)
def test_truncated_bag_replays_up_to_the_break_or_says_why(params, tmp_path, capsys,
                                                           storage):
    bag = tmp_path / "whole"
    bags.write_simulated_drop(make_drop(params), bag, storage=storage)
    (data,) = [p for p in bag.iterdir() if p.suffix in (".db3", ".mcap")]
    blob = data.read_bytes()
    data.write_bytes(blob[: len(blob) * 2 // 3])
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "o")
    assert status in (1, 2)
    if status == 2:   # the storage cannot even be opened: said in one line
        assert err.startswith("anchor-replay: error: ") and err.count("\n") == 1
        assert str(bag) in err
    else:             # replayed up to the break, which is named
        assert "the bag is truncated or corrupt after /" in err and "message #" in err
        assert (tmp_path / "o" / "metadata.yaml").is_file()


def _cut_sample(tmp_path, percent: int, name: str = "mcap.mcap") -> Path:
    """Copy the sample mcap bag with its storage file cut at ``percent`` of its bytes."""
    bag = tmp_path / f"cut{percent}"
    bag.mkdir()
    shutil.copy(SAMPLE / "mcap" / "metadata.yaml", bag)
    blob = (SAMPLE / "mcap" / "mcap.mcap").read_bytes()
    (bag / name).write_bytes(blob[: len(blob) * percent // 100])
    return bag


@pytest.fixture(scope="module")
def sample_finals(tmp_path_factory):
    """Return the /final_depth values of the whole sample mcap bag's replay."""
    out = tmp_path_factory.mktemp("whole") / "o"
    assert replay_cli.main([str(SAMPLE / "mcap"), "--out", str(out)]) == 0
    return [m.data for raw, m in read_all(out, ["/final_depth"])]


def test_an_mcap_cut_at_half_is_replayed_as_a_stream_up_to_the_cut(
        tmp_path, capsys, sample_finals):
    """
    Check a sample mcap cut at 50 % (inside its one chunk, no summary).

    Read front to back as far as its records are whole: replayed and written up to the
    cut, which is named (the last message read and the byte), exit 1.
    """
    bag = _cut_sample(tmp_path, 50)
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "o")
    assert status == 1, err
    assert "mcap.mcap has no summary: read as a stream, 205 messages, up to the cut; the " \
        "file is cut off at byte 23154" in err
    assert f"{bag}: the bag is truncated or corrupt after /speed message #135 (bag time " \
        in err
    assert "replayed what came before" in err and "mcap recover" not in err
    finals = [m.data for raw, m in read_all(tmp_path / "o", ["/final_depth"])]
    assert 0 < len(finals) < len(sample_finals)
    assert finals == sample_finals[:len(finals)]


def test_an_mcap_cut_in_its_summary_replays_every_message(tmp_path, capsys, sample_finals):
    """At 90 % the cut is after the messages (metadata.yaml's count): all of it, exit 0."""
    bag = _cut_sample(tmp_path, 90)
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "o")
    assert status == 0, err
    assert "mcap.mcap has no summary: read as a stream, every message (the cut is after " \
        "them); the file is cut off at byte 41677" in err
    assert [m.data for raw, m in read_all(tmp_path / "o", ["/final_depth"])] == sample_finals


def test_garbage_metadata_beside_an_intact_mcap_says_what_to_do(tmp_path, capsys,
                                                                sample_finals):
    """The hint is one the installed tools carry out (no `mcap recover`): and it works."""
    bag = tmp_path / "garbled"
    shutil.copytree(SAMPLE / "mcap", bag)
    (bag / "metadata.yaml").write_text("::: [garbage\n")
    status, _, err = run_cli(capsys, bag, "--out", tmp_path / "o")
    assert status == 2 and err.count("\n") == 1
    assert "metadata.yaml is not a rosbag2 metadata file; move metadata.yaml aside and " \
        "mcap.mcap is read directly" in err
    assert "mcap recover" not in err
    (bag / "metadata.yaml").rename(tmp_path / "metadata.yaml.bad")
    status, _, err = run_cli(capsys, bag, "--out", tmp_path / "o")
    assert status == 0, err
    assert [m.data for raw, m in read_all(tmp_path / "o", ["/final_depth"])] == sample_finals


def test_garbage_files_are_clear_errors(tmp_path, capsys):
    status, _, err = run_cli(capsys, tmp_path / "missing", "--out", tmp_path / "o")
    assert status == 2 and "no such bag" in err
    empty = tmp_path / "empty"
    empty.mkdir()
    status, _, err = run_cli(capsys, empty, "--out", tmp_path / "o")
    assert status == 2 and "not a rosbag2 bag" in err
    junk = tmp_path / "junk"
    junk.mkdir()
    (junk / "metadata.yaml").write_text("rosbag2_bagfile_information: [1, 2\n")
    status, _, err = run_cli(capsys, junk, "--out", tmp_path / "o")
    assert status == 2 and "cannot open the bag" in err
    fake = tmp_path / "fake.mcap"
    fake.write_bytes(b"not an mcap file at all")
    status, _, err = run_cli(capsys, fake, "--out", tmp_path / "o")
    assert status == 2 and "cannot open the bag" in err


def test_remap_renames_recorded_topics(small_bag, small_direct, tmp_path, capsys):
    bag = rewrite(small_bag, tmp_path / "renamed",
                  rename={"/drop_height": "/sensors/altimeter", "/speed": "/ins/velocity"})
    status, _, err = run_cli(capsys, bag, "--out", tmp_path / "a")
    assert status == 2 and "/sensors/altimeter (sensor_msgs/msg/Range)" in err
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "b", "--remap",
                               "/sensors/altimeter:=/drop_height", "--remap",
                               "ins/velocity:=speed")
    assert status == 0
    direct = small_direct
    finals = [m.data for raw, m in read_all(tmp_path / "b", ["/final_depth"])]
    assert finals == [r.prediction.final_depth for r in direct.predictions]
    status, _, err = run_cli(capsys, bag, "--out", tmp_path / "c", "--remap",
                             "/sensors/altimeter:=/soil")
    assert status == 2
    assert "--remap: /sensors/altimeter and /soil would both be /soil" in err \
        or "--remap: /soil and /sensors/altimeter would both be /soil" in err
    with pytest.raises(SystemExit):
        replay_cli.main([str(bag), "--out", str(tmp_path / "c"), "--remap", "nothing"])
    with pytest.raises(SystemExit):
        replay_cli.main([str(bag), "--out", str(tmp_path / "c"), "--remap", "/a:=/x",
                         "--remap", "/b:=/x"])
    capsys.readouterr()


def test_rewound_stamps_reset_the_inputs(small_bag, tmp_path, capsys):
    """
    Check that rewound stamps reset the inputs.

    A recording of a looped playback made without sim time: bag time runs on, the
    header stamps start again. With an input timeout that lets old stamps in, the
    tracker resets at the jump and the second pass predicts as the first did; with the
    default timeout the old stamps are refused as stale, as the node would.
    """
    messages, topics = recorded(small_bag)   # make_drop(params, seed=3), recorded
    shift = messages[-1].timestamp - messages[0].timestamp + 500_000_000
    bag = tmp_path / "looped"
    with bags.BagWriter(bag) as writer:
        for topic, info in topics.items():
            writer.add_topic(topic, info.msgtype, info.offered_qos)
        for loop in range(2):
            for raw in messages:   # the same header stamps, later bag time
                writer.write_raw(raw.topic, raw.timestamp + loop * shift, raw.data)
    lenient = tmp_path / "lenient.yaml"
    lenient.write_text("/**:\n  ros__parameters:\n    node: {input_timeout: 3600.0}\n")
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "o", "--params-file",
                               lenient)
    assert status == 0
    assert "input resets: 1" in out
    assert "older than the newest input (time jumped back)" in out
    finals = [m.data for raw, m in read_all(tmp_path / "o", ["/final_depth"])]
    half = len(finals) // 2
    assert len(finals) % 2 == 0 and finals[:half] == finals[half:]
    # Strict: the second pass's stamps are refused as stale, and a refused sample
    # changes nothing, so no reset (it once reset the inputs before refusing).
    status, out, err = run_cli(capsys, bag, "--out", tmp_path / "strict")
    assert status == 0
    assert "input resets" not in out and "stale: stamp" in out


def test_usage_errors(capsys):
    for args in (["x"], ["x", "--play", "--out", "y"], ["x", "--play", "--rate", "0"]):
        with pytest.raises(SystemExit) as exc:
            replay_cli.main(args)
        assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "give --out OUT" in err and "go with offline replay, not --play" in err
    assert "--rate 0: must be > 0" in err


def test_bad_params_file_is_a_clear_error(tmp_path, capsys):
    bad = tmp_path / "p.yaml"
    bad.write_text("/**:\n  ros__parameters:\n    anchor: {mass: -1.0}\n")
    status, _, err = run_cli(capsys, SAMPLE / "mcap", "--out", tmp_path / "o",
                             "--params-file", bad)
    assert status == 2 and "anchor.mass = -1.0" in err
    assert not (tmp_path / "o").exists()


def test_partial_params_file_overlays_the_bundled_one(tmp_path, capsys, params):
    partial = tmp_path / "p.yaml"
    partial.write_text("/**:\n  ros__parameters:\n    soil: {strength_gradient: 2500.0}\n"
                       "    node: {frame_id: seabed}\n")
    loaded, settings, _ = replay.load_config(partial)
    assert loaded == params.updated({"soil.strength_gradient": 2500.0})
    assert settings.frame_id == "seabed"


def test_a_write_failure_is_an_output_not_written(tmp_path, capsys, monkeypatch):
    """
    Check that a write failure is an output not written (exit 1).

    Disk full while writing OUT: one error line naming the bag, no traceback, exit 1
    (an output not written), nothing left behind.
    """
    from rosbags.rosbag2 import Writer

    calls = []

    def full(self, connection, timestamp, data):
        calls.append(timestamp)
        if len(calls) > 5:
            raise OSError(28, "No space left on device")
    monkeypatch.setattr(Writer, "write", full)
    status, out, err = run_cli(capsys, SAMPLE / "sqlite3", "--out", tmp_path / "o")
    assert status == 1
    assert "cannot write /" in err and "No space left on device" in err
    assert "Traceback" not in err
    assert not (tmp_path / "o").exists() and list(tmp_path.iterdir()) == []


def test_a_failure_to_finish_out_is_an_output_not_written(small_bag, tmp_path, capsys,
                                                          monkeypatch):
    from rosbags.rosbag2 import Writer

    def broken(self):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(Writer, "close", broken)
    status, out, err = run_cli(capsys, small_bag, "--out", tmp_path / "o")
    assert status == 1
    assert "cannot finish the bag" in err and "No space left on device" in err
    assert not (tmp_path / "o").exists()


def test_the_command_line_opens_the_bag_once(small_bag, small_direct, tmp_path, capsys,
                                             monkeypatch):
    """
    Check that anchor-replay --out opens BAG once: its storage and the replay.

    replay() takes the open bag and leaves it open for its caller; the run is that of the
    path (the small bag's library replay).
    """
    opened = []
    init = bags.BagReader.__init__

    def counted(self, path):
        opened.append(Path(path))
        init(self, path)
    monkeypatch.setattr(bags.BagReader, "__init__", counted)
    status, out, _ = run_cli(capsys, small_bag, "--out", tmp_path / "o")
    assert status == 0 and opened == [small_bag]
    assert f"predictions written: {len(small_direct.predictions)}" in out
    with bags.BagReader(small_bag) as reader:
        run = replay.replay(reader, *replay.load_config(None)[:2])
        assert reader._reader.is_open
    assert run.bag == small_direct.bag and run.storage == small_direct.storage
    assert [(r.bag_time_ns, r.request, r.prediction.final_depth) for r in run.records] == \
        [(r.bag_time_ns, r.request, r.prediction.final_depth) for r in small_direct.records]
