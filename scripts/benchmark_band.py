#!/usr/bin/env python3
# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Speed benchmark of the band (issue 11): the vectorised ensemble against scalar predict.

On the bundled config/params.yaml anchor, with six parameters varied (strength scale,
strength gradient, adhesion, rate parameter, density, drag coefficient), times in one run:

* one scalar ``predict(params, impact_speed=20.0)`` with its tables built (median);
* 10,000 samples from the same mudline state: the ensemble integration alone
  (``band.run``) and the whole ``predict_band`` (percentiles, speed band, tornado),
  against the limit of 150 scalar predictions (target 100);
* the default 16,384 samples from an in-water state (``drop_height=30``), target 0.5 s;
* the per-sample agreement of the ensemble with scalar predict on a few samples.

Minima of repeated runs after a warm-up, in wall time and in this process's CPU time
(other jobs on a shared machine add wall time, not CPU time; the targets are judged on
CPU time, i.e. the cost on one core); the samples and tables are built (and cached)
before timing,
as they are for every update in the node. Exit status 1 only if the agreement fails
(1e-4 relative in final depth); speed is reported, not enforced (machine dependent).

    python scripts/benchmark_band.py [--repeat N]
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np
from bench_common import machine, timed_runs

from anchor_predictor.model import load_parameters, predict, predict_band
from anchor_predictor.parameter_files import default_params_path
from anchor_predictor.physics.studies import band

# Issue 11: 10,000 samples from a mudline state cost at most 150 scalar predicts, target 100.
LIMIT, TARGET = 150.0, 100.0
VARIED = {"soil.strength_scale": 0.25, "soil.strength_gradient": 0.2,
          "soil.adhesion_factor": 0.25, "soil.rate_parameter": 0.4, "soil.density": 0.08,
          "anchor.drag_coefficient": 0.3}


def best_time(call, repeat: int, warmup: int = 2, clock=time.perf_counter) -> float:
    """
    Return the minimum time of ``call()`` (s) over ``repeat`` runs.

    The timed runs follow ``warmup`` untimed ones; the minimum is taken because on a
    shared machine other jobs only ever add time. ``clock`` is wall (perf_counter) or
    this process's CPU time (process_time, which a loaded machine does not inflate).
    """
    return min(timed_runs(call, repeat, warmup, clock))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=7, help="timed repetitions (7)")
    args = parser.parse_args(argv)
    params = load_parameters(default_params_path())
    print(f"anchor_predictor band benchmark  ({machine()})")
    print("varied: " + ", ".join(f"{k} cov {v:g}" for k, v in VARIED.items()))

    def with_samples(n):
        return params.updated({"uncertainty.parameters": list(VARIED),
                               "uncertainty.cov": list(VARIED.values()),
                               "uncertainty.samples": n})

    p10k, p16k = with_samples(10_000), with_samples(16_384)
    ens10k = band.ensemble_for(p10k)
    band.ensemble_for(p16k)
    cases = {
        "scalar": (lambda: [predict(params, impact_speed=20.0) for _ in range(20)], 20),
        "build": (lambda: band.Ensemble(p16k), 1),
        "integrate": (lambda: band.run(ens10k, 0.0, 20.0), 1),
        "whole": (lambda: predict_band(p10k, impact_speed=20.0), 1),
        "water": (lambda: predict_band(p16k, drop_height=30.0), 1),
    }
    wall, cpu = {}, {}
    for name, (call, per) in cases.items():
        wall[name] = best_time(call, args.repeat) / per
        cpu[name] = best_time(call, args.repeat, clock=time.process_time) / per

    result = predict_band(p10k, impact_speed=20.0)
    worst = 0.0
    for i in np.linspace(0, 9999, 12).astype(int):
        values = {k: float(ens10k.values[k][i]) for k in VARIED}
        depth = predict(params.updated(values), impact_speed=20.0).final_depth
        worst = max(worst, abs(result.final_depth[i] - depth) / depth)

    def row(label, name, target=None):
        text = f"{label:<50}"
        for clock, times in (("wall", wall), ("cpu", cpu)):
            ratio = times[name] / times["scalar"]
            text += f"  {clock} {times[name] * 1e3:8.2f} ms = {ratio:6.1f} scalar"
        if target is not None:
            ratio = cpu[name] / cpu["scalar"]
            verdict = ('met' if ratio <= target else 'limit met' if ratio <= LIMIT
                       else 'MISSED')
            text += f"   limit {LIMIT:g} (target {target:g}): {verdict}"
        print(text)

    print()
    print(f"{'scalar predict, impact_speed=20 m/s':<50}  wall {wall['scalar'] * 1e3:8.3f} ms"
          f"  cpu {cpu['scalar'] * 1e3:8.3f} ms")
    row("samples + tables, 16,384 (once per parameter set)", "build")
    row("10,000 samples, mudline: ensemble integration", "integrate", TARGET)
    row("10,000 samples, mudline: whole predict_band", "whole", TARGET)
    print(f"{'16,384 samples, drop_height=30 m: predict_band':<50}  wall "
          f"{wall['water'] * 1e3:8.2f} ms  cpu {cpu['water'] * 1e3:8.2f} ms   "
          f"target < 500 ms: {'met' if cpu['water'] < 0.5 else 'MISSED'}")
    print()
    print(f"P10/P50/P90 final depth (10,000, mudline)  {result.final_depth_p10:.3f} / "
          f"{result.final_depth_p50:.3f} / {result.final_depth_p90:.3f} m, "
          f"failed {result.failed}, driver {result.driver}")
    print(f"worst per-sample difference to scalar predict (12 samples)  {worst:.2e}   "
          f"required <= 1e-4: {'met' if worst <= 1e-4 else 'MISSED'}")
    return 0 if worst <= 1e-4 else 1


if __name__ == "__main__":
    sys.exit(main())
