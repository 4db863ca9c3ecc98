# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Check the tracker's parts one at a time: the measured state, the health, the validator.

Each part is driven without a Tracker around it, against what the rules in
docs/ros_interface.md say, and the tracker is checked to be exactly their composition
(one request slot, the same status as the health builds from its snapshot).
"""

import dataclasses

import pytest

from anchor_predictor.parameter_files import default_params_path, load_parameters
from anchor_predictor.physics.prediction.predictor import predict
from anchor_predictor.ros.entry import EXECUTABLES, started_as_executable
from anchor_predictor.tracking import (HEIGHT, PARAMETER, SOIL, SPEED, ERROR, OK, WARN,
                                       InputRejected, Sample, Settings, Tracker, load_config)
from anchor_predictor.tracking import parameter_updates
from anchor_predictor.tracking.health import REJECTION_HOLD_S, Health, Snapshot
from anchor_predictor.tracking.measured import Measured
from anchor_predictor.tracking.requests import Request
from anchor_predictor.tracking.status import INPUTS_STALE, NO_FRESH_HEIGHT

from ..tracking_feed import MS, S, T0


def _snapshot(**changes) -> Snapshot:
    base = Snapshot(now_ns=T0, newest_stamp_ns=T0, has_height=True, problem="",
                    at_rest=False, rest_depth=None, rest_stamp_ns=None,
                    implausible=((HEIGHT, 0), (SPEED, 0)), requests_coalesced=0,
                    input_timeout=1.0)
    return dataclasses.replace(base, **changes)


# -- Measured: the state to predict from ------------------------------------------------

def test_measured_pairs_the_height_with_the_nearest_speed(params):
    m = Measured()
    m.height = Sample(T0, 20.0)
    m.speeds.extend([Sample(T0 - 40 * MS, 4.0), Sample(T0 + 10 * MS, 5.0)])
    state = m.next_state(params, Settings(), T0 + 10 * MS)
    assert (state.drop_height, state.speed, state.stamp_ns) == (20.0, 5.0, T0 + 10 * MS)
    assert state.source == "altimeter" and state.tip_depth is None and m.problem == ""
    # The same measurements are the same state; other parameters another one.
    assert m.next_state(params, Settings(), T0 + 10 * MS).key == state.key
    stiffer = params.updated({"soil.strength_gradient": 1800.0})
    assert m.next_state(stiffer, Settings(), T0 + 10 * MS).key != state.key
    request = state.request(7, params, SPEED)
    assert request == Request(7, params, 20.0, 5.0, T0 + 10 * MS, T0, T0 + 10 * MS, SPEED)


def test_measured_says_why_there_is_no_state(params):
    m = Measured()
    assert m.next_state(params, Settings(), T0) is None and m.problem == ""
    m.height = Sample(T0, 20.0)
    # Just inside the timeout the height is predicted from; just past it, not.
    assert m.next_state(params, Settings(input_timeout=1.0), T0 + S) is not None
    assert m.next_state(params, Settings(input_timeout=1.0), T0 + S + 1) is None
    assert m.problem == NO_FRESH_HEIGHT
    # In the soil: a dead-reckoned state, stale once its newest speed sample is.
    m.height = Sample(T0, 0.5)
    m.speeds.extend([Sample(T0 + 50 * MS, 20.0), Sample(T0 + 100 * MS, 20.0)])
    m.dr.restart(m.height, m.speeds, 1.0)
    state = m.next_state(params, Settings(), T0 + 100 * MS)
    assert state.source == "dead reckoning"
    assert state.tip_depth == pytest.approx(-0.5 + 20.0 * 0.1, abs=1e-12)
    assert m.next_state(params, Settings(), T0 + 100 * MS + S + 1) is None
    assert m.problem == INPUTS_STALE


def test_measured_clear_names_what_it_held(params):
    m = Measured()
    assert m.clear(1.0) == ()
    m.height = Sample(T0, 20.0)
    m.speeds.append(Sample(T0, 1.0))
    names, described = m.held()
    assert names == ("drop_height", "speed samples")
    assert described == ["drop_height 20 m", "1 speed samples"]
    assert m.clear(1.0) == ("drop_height", "speed samples")
    assert m.height is None and not m.speeds and m.held() == ((), [])


# -- Health: events in, status out ------------------------------------------------------

def test_health_summary_follows_the_priority_of_its_tasks(params):
    h = Health()
    assert h.status(_snapshot(has_height=False)).message == "waiting for drop_height"
    assert h.status(_snapshot()).message == "waiting for the first prediction"
    prediction = predict(params, drop_height=20.0, speed=5.0)
    request = Request(1, params, 20.0, 5.0, T0, T0, T0, HEIGHT)
    result = h.result(request, prediction, 0.002)
    assert result.final_depth == prediction.final_depth and h.predictions_made == 1
    assert (h.status(_snapshot()).level, h.status(_snapshot()).message) == (OK, "predicting")
    # Stale beats a problem, a rejection beats both, a failed prediction beats everything.
    stale = _snapshot(now_ns=T0 + 2 * S, problem="some problem")
    assert h.status(stale).message == INPUTS_STALE
    assert h.status(_snapshot(problem="some problem")).message == "some problem"
    h.rejected(InputRejected(SPEED, "too fast"), T0)
    assert h.status(stale).message == "speed rejected: too fast"
    h.failure("no solution")
    status = h.status(stale)
    assert (status.level, status.message) == (ERROR, "prediction failed: no solution")
    assert h.last_error == "prediction: no solution" and h.prediction_errors == 1
    # A success clears the failure; the rejection still shows until its hold is over.
    h.result(request, prediction, 0.002)
    assert h.status(_snapshot()).level == WARN
    held = _snapshot(now_ns=T0 + int(REJECTION_HOLD_S * S))
    assert h.status(held).message == "speed rejected: too fast"
    over = _snapshot(now_ns=T0 + int(REJECTION_HOLD_S * S) + 1, newest_stamp_ns=T0 + 6 * S)
    assert h.status(over).message == "predicting"


def test_health_values_come_from_the_snapshot_and_the_events(params):
    h = Health()
    h.rejected(InputRejected(HEIGHT, "nan"), T0)
    h.accepted(HEIGHT)
    h.reset("test")
    h.range_read("too close")
    h.ignored_out_of_order()
    values = dict(h.status(_snapshot(implausible=((HEIGHT, 2), (SPEED, 3)),
                                     requests_coalesced=4, at_rest=True, rest_depth=1.5,
                                     rest_stamp_ns=T0)).values)
    assert values["rejected drop_height"] == "1" and values["inputs_rejected"] == "1"
    assert (values["implausible drop_height"], values["implausible speed"]) == ("2", "3")
    assert values["requests_coalesced"] == "4" and values["resets"] == "1"
    assert values["last_reset"] == "test" and values["inputs_out_of_order"] == "1"
    assert values["ranges too close (-Inf)"] == "1"
    assert (values["at_rest"], values["rest depth (m)"]) == ("true", "1.5000")
    assert values["input_age (s)"] == "0.000"
    # The shown rejection was cleared by the accepted input of its kind.
    assert h.status(_snapshot()).message == "waiting for the first prediction"


# -- the validator: stateless -----------------------------------------------------------

def test_updates_return_new_values_and_leave_the_old_alone(params):
    settings = Settings()
    new_params, new_settings = parameter_updates.updated(
        params, settings, {"soil.strength_gradient": 1800.0, "node.max_skew": 0.1,
                           "use_sim_time": True})
    assert new_params.soil_strength_gradient == 1800.0 and new_settings.max_skew == 0.1
    assert params.soil_strength_gradient == 1500.0 and settings.max_skew == 0.05
    with pytest.raises(InputRejected) as refused:
        parameter_updates.updated(params, settings, {"node.max_skew": -1.0})
    assert refused.value.kind == PARAMETER and "node.max_skew" in refused.value.reason
    changes, soil_params = parameter_updates.soil_updated(
        params, settings, "soil.strength_gradient: 1700.0")
    assert changes == {"soil.strength_gradient": 1700.0}
    assert soil_params.soil_strength_gradient == 1700.0
    with pytest.raises(InputRejected) as refused:
        parameter_updates.soil_updated(params, settings, "soil.strength_gradient: -1.0")
    assert refused.value.kind == SOIL


# -- the composition --------------------------------------------------------------------

def test_the_tracker_coalesces_through_its_one_slot(params):
    tracker = Tracker(params)
    tracker.height(T0, 20.0, T0)
    tracker.height(T0 + 100 * MS, 19.0, T0 + 100 * MS)
    assert tracker.requests_coalesced == 1
    assert tracker.take(timeout=0).drop_height == 19.0
    assert tracker.take(timeout=0) is None
    tracker.height(T0 + 200 * MS, 18.0, T0 + 200 * MS)
    cleared = tracker.reset("test")
    assert "pending request" in cleared.names and cleared.summary.endswith("a pending request")
    assert tracker.take(timeout=0) is None
    tracker.stop()
    assert tracker.stopped and not tracker.height(T0 + 300 * MS, 17.0, T0 + 300 * MS).requested


def test_the_tracker_status_is_the_health_of_its_snapshot(params):
    tracker = Tracker(params)
    tracker.height(T0, 20.0, T0)
    tracker.run_pending()
    status = tracker.status(T0 + 10 * MS)
    assert status == Health.status(tracker.health, _snapshot(
        now_ns=T0 + 10 * MS, implausible=tuple(tracker.measured.gates.refused.items()),
        newest_height_ns=T0, echo_expected=True, max_skew=0.05))


def test_the_executables_are_recognised_by_script_and_module():
    for script, module in EXECUTABLES.items():
        assert started_as_executable([f"/usr/bin/{script}", "--ros-args"], [])
        assert started_as_executable(["-m"], ["python3", "-u", "-m", module, "--ros-args"])
    assert not started_as_executable(["/usr/bin/anchor-replay"], ["python3", "x"])
    assert not started_as_executable(["-m"], ["python3", "-m", "pytest", "-m", "ros"])
    assert not started_as_executable(["-c"], ["python3", "-c", "-m"])


def test_a_file_for_the_lifecycle_node_serves_every_tool(params, tmp_path):
    """The node's ``autostart`` in a shared params file: the tools read the same values."""
    shared = tmp_path / "mission.yaml"
    shared.write_text("/**:\n  ros__parameters:\n    autostart: false\n"
                      "    soil:\n      strength_gradient: 1800.0\n")
    loaded, settings, _ = load_config(shared)
    assert loaded == params.updated({"soil.strength_gradient": 1800.0})
    assert settings == Settings()
    full = tmp_path / "full.yaml"
    full.write_text(default_params_path().read_text(encoding="utf-8")
                    + "anchor_predictor:\n  ros__parameters:\n    autostart: true\n")
    assert load_parameters(full) == params


def test_nearest_speed_sample_is_the_brute_force_nearest_the_earliest_on_ties():
    """Bisection against the scan it replaced: the nearest stamp, the earliest of ties."""
    import random

    from anchor_predictor.tracking.inputs import Sample
    from anchor_predictor.tracking.pairing import nearest_sample

    rng = random.Random(20261217)
    for _ in range(2000):
        stamps = sorted(rng.choices(range(0, 60), k=rng.randint(1, 12)))
        samples = [Sample(t, float(i)) for i, t in enumerate(stamps)]
        query = rng.randint(-5, 65)
        expected = min(samples, key=lambda s: abs(s.stamp_ns - query))
        assert nearest_sample(samples, query) is expected, (stamps, query)


def test_a_status_headline_has_the_whole_statuses_level_and_message():
    """The gate's cheap headline (no key values) decides as the whole status would."""
    from anchor_predictor.tracking.status import StatusGate

    tracker = Tracker(load_parameters(default_params_path()), Settings())
    gate = StatusGate()
    for feed in (lambda: None, lambda: tracker.height(T0, 30.0, T0),
                 lambda: tracker.height(T0 + 10 * MS, float("nan"), T0 + 10 * MS)):
        feed()
        whole, headline = tracker.status(T0 + 20 * MS), tracker.status(T0 + 20 * MS, False)
        assert (headline.level, headline.message) == (whole.level, whole.message)
        assert headline.values == () and whole.values
        assert gate.changed(headline) and gate.admit(whole)
        assert not gate.changed(headline) and not gate.admit(whole)
        assert gate.admit_built(lambda values: tracker.status(T0 + 20 * MS, values)) is None
        forced = gate.admit_built(lambda values: tracker.status(T0 + 20 * MS, values), True)
        assert forced == whole
