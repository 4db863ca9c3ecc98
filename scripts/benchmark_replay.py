#!/usr/bin/env python3
# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Throughput of the offline replay (``anchor-replay BAG --out OUT``) on the sample bag.

For each storage of data/sample_installation, times a whole offline replay as the
command line runs it once its modules are loaded: open the bag, feed every input
through the node's tracker, predict every state, write every output into a new bag of
the same storage, close it. Reports the median over repetitions (after one warm-up,
which also builds the model's tables) of:

* input messages per second and predictions per second;
* the real-time factor: the recording's duration over the replay's wall time (the
  target is at least 50);
* the same without an output bag (the analysis alone, as with only ``--csv``);
* the whole command line in this process (``replay_cli.main``: the parameter file read,
  BAG opened for its storage and replayed, OUT written, the summary printed).

The figure depends on the recording: almost all the time is the model, about 1 ms per
prediction, and a prediction is made for every new state (here one per altimeter
reading while the anchor is above the mudline). Exit status 1 if the replay's final
prediction differs from the library's prediction for that state (a correctness
failure); the speed target is reported as met or missed without changing the status.

    python scripts/benchmark_replay.py [--repeat N]
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import io
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from anchor_predictor import bags  # noqa: E402
from bench_common import machine  # noqa: E402

from anchor_predictor import replay  # noqa: E402
from anchor_predictor.cli import replay as replay_cli  # noqa: E402
from anchor_predictor.model import predict  # noqa: E402

SAMPLE = ROOT / "data" / "sample_installation"
TARGET_REALTIME = 50.0


def timed(call, repeat: int) -> list[float]:
    """Wall times (s) of ``repeat`` calls after one untimed warm-up, collector paused."""
    call()
    times = []
    for _ in range(repeat):
        gc.collect()
        gc.disable()
        try:
            start = time.perf_counter()
            call()
            times.append(time.perf_counter() - start)
        finally:
            gc.enable()
    return times


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("--repeat", type=int, default=9)
    args = parser.parse_args(argv)
    params, settings, _ = replay.load_config(None)
    print(f"{machine()}; median of {args.repeat} after a warm-up")
    failed = False
    with tempfile.TemporaryDirectory(prefix="anchor_replay_bench_") as tmp:
        for storage in bags.STORAGES:
            bag = SAMPLE / storage
            with bags.BagReader(bag) as reader:
                duration = (reader.end_time - reader.start_time) / 1e9
            counter = iter(range(10**6))
            result = {}

            def with_output():
                out = Path(tmp) / f"{storage}_{next(counter)}"
                with replay.OutputBag(out, storage=storage, force=False,
                                      custom_data={}) as sink:
                    result["run"] = replay.replay(bag, params, settings, sink=sink)

            def analysis_only():
                replay.replay(bag, params, settings)

            def command_line():
                out = Path(tmp) / f"{storage}_{next(counter)}"
                with contextlib.redirect_stdout(io.StringIO()), \
                        contextlib.redirect_stderr(io.StringIO()):
                    assert replay_cli.main([str(bag), "--out", str(out)]) == 0

            full = statistics.median(timed(with_output, args.repeat))
            bare = statistics.median(timed(analysis_only, args.repeat))
            cli = statistics.median(timed(command_line, args.repeat))
            run = result["run"]
            inputs = sum(run.inputs_read.values())
            made = len(run.predictions)
            print(f"{storage:8s} {duration:.2f} s recording, {inputs} inputs, {made} "
                  f"predictions, {sum(run.outputs_written.values())} outputs")
            print(f"  with OUT bag:   {full * 1e3:7.1f} ms  {inputs / full:7.0f} inputs/s  "
                  f"{made / full:6.0f} predictions/s  {duration / full:5.1f}x real time")
            print(f"  analysis only:  {bare * 1e3:7.1f} ms  {inputs / bare:7.0f} inputs/s  "
                  f"{made / bare:6.0f} predictions/s  {duration / bare:5.1f}x real time")
            print(f"  command line:   {cli * 1e3:7.1f} ms  {inputs / cli:7.0f} inputs/s  "
                  f"{made / cli:6.0f} predictions/s  {duration / cli:5.1f}x real time")
            met = duration / full >= TARGET_REALTIME
            print(f"  target >= {TARGET_REALTIME:g}x real time with OUT: "
                  f"{'met' if met else 'MISSED'}")
            final = run.final
            q = final.request
            start = ({"tip_depth": q.tip_depth} if q.in_soil   # dead-reckoned, in the clay
                     else {"drop_height": q.drop_height})
            expected = predict(q.params, speed=q.speed, **start).final_depth
            if final.prediction.final_depth != expected:
                print(f"  FAIL: final depth {final.prediction.final_depth!r} != library "
                      f"{expected!r}")
                failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
