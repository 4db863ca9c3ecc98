# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Parallel test processes each have a ROS domain of their own and do not hear each other.

`make test` runs the suite in pytest-xdist workers; conftest.py claims a locked
ROS_DOMAIN_ID per process, so per worker. Checked over DDS, not assumed: a run with two
xdist workers and, at the same time, a second run of its own, each process executing a
probe under test/conftest.py (loaded as a plugin) that publishes its name on one topic
and listens to it. Every probe hears itself (DDS works there) and no other, in
distinct domains, while all of them talk at once (a barrier on files lines them up).
"""

import json
import os
import subprocess
import sys
import textwrap

from ..helpers import REPO

PROBE = textwrap.dedent('''
    import json, os, time
    from pathlib import Path

    import pytest

    OUT = Path(os.environ["PROBE_OUT"])
    EXPECTED = int(os.environ["PROBE_COUNT"])


    @pytest.mark.ros
    def test_probe():
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from rclpy.signals import SignalHandlerOptions
        from std_msgs.msg import String

        me = os.environ.get("PYTEST_XDIST_WORKER", "solo") + "-" + str(os.getpid())
        context = Context()
        rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
        node = rclpy.create_node("probe", context=context)
        heard = set()
        qos = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
        node.create_subscription(String, "/parallel_probe", lambda m: heard.add(m.data), qos)
        pub = node.create_publisher(String, "/parallel_probe", qos)
        (OUT / f"{me}.ready").write_text("")
        deadline = time.monotonic() + 120.0
        while len(list(OUT.glob("*.ready"))) < EXPECTED and time.monotonic() < deadline:
            time.sleep(0.05)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        start = time.time()
        end = time.monotonic() + 4.0
        while time.monotonic() < end:
            pub.publish(String(data=me))
            executor.spin_once(timeout_sec=0.05)
        stop = time.time()
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
        (OUT / f"{me}.json").write_text(json.dumps({
            "domain": os.environ["ROS_DOMAIN_ID"], "heard": sorted(heard),
            "start": start, "stop": stop}))
''')


def test_xdist_workers_and_concurrent_runs_are_isolated(tmp_path):
    (tmp_path / "test_probe.py").write_text(PROBE)
    out = tmp_path / "out"
    out.mkdir()
    env = dict(os.environ, PROBE_OUT=str(out), PROBE_COUNT="3",
               PYTHONPATH=os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]))
    env.pop("ROS_DOMAIN_ID", None)      # each process claims its own, as conftest.py does
    for name in [n for n in env if n.startswith("PYTEST_XDIST_")]:
        env.pop(name)                   # this test may itself run in an xdist worker
    common = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
              "-p", "test.conftest", "test_probe.py"]
    runs = [subprocess.Popen(common + ["-n", "2", "--dist", "each"], cwd=tmp_path, env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True),
            subprocess.Popen(common + ["-p", "no:xdist"], cwd=tmp_path, env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)]
    outputs = [run.communicate(timeout=300)[0] for run in runs]
    for run, output in zip(runs, outputs):
        assert run.returncode == 0, output[-3000:]
    probes = {p.stem: json.loads(p.read_text()) for p in out.glob("*.json")}
    assert len(probes) == 3, (probes, outputs)
    assert sorted(name.split("-")[0] for name in probes) == ["gw0", "gw1", "solo"]
    assert len({p["domain"] for p in probes.values()}) == 3, probes
    for name, probe in probes.items():
        assert probe["heard"] == [name], (name, probe)     # itself, and nobody else
    # They talked at the same time: every window overlaps every other.
    assert max(p["start"] for p in probes.values()) < min(p["stop"] for p in probes.values())
