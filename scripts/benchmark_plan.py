#!/usr/bin/env python3
# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Speed of drop planning (``plan_drop``), printed.

The deterministic inverse on the bundled config/params.yaml and the 90 %-confidence plan on
config/scenarios/figure3_uncertain.yaml with the default 16,384 samples, beside one
``predict_band`` call from the planned height in the same run (the unit the planner
spends). Wall and CPU (process) time, median of a few repetitions, each with the
ensemble cache cleared so that every plan builds its tables. Target: a plan with the
default samples under 2 s; reported as met or missed, it does not change the exit
status (exit 1 only if a plan misses its target depth by more than 1 cm).

    python scripts/benchmark_plan.py [--repeat N]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from anchor_predictor.model import load_parameters, plan_drop, predict, predict_band
from anchor_predictor.physics.studies import band

REPO = Path(__file__).resolve().parent.parent
TARGET_S = 2.0


def timed(call, repeat: int):
    walls, cpus, result = [], [], None
    for _ in range(repeat):
        band.ensemble_for.cache_clear()
        w, c = time.perf_counter(), time.process_time()
        result = call()
        walls.append(time.perf_counter() - w)
        cpus.append(time.process_time() - c)
    return statistics.median(walls), statistics.median(cpus), result


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    site = load_parameters(REPO / "config" / "params.yaml")
    uncertain = load_parameters(REPO / "config" / "scenarios" / "figure3_uncertain.yaml")
    status = 0
    wall, cpu, plan = timed(lambda: plan_drop(site, 40.0), args.repeat)
    miss = abs(predict(site, drop_height=plan.drop_height).final_depth - 40.0)
    print(f"deterministic plan, target 40 m: H = {plan.drop_height:.3f} m, "
          f"{plan.evaluations} predictions, wall {wall * 1e3:.1f} ms, cpu {cpu * 1e3:.1f} ms, "
          f"forward miss {miss * 100:.3f} cm")
    status |= miss > 0.01
    wall, cpu, plan = timed(lambda: plan_drop(uncertain, 35.0, 0.9), args.repeat)
    one_wall, one_cpu, one = timed(lambda: predict_band(uncertain,
                                                        drop_height=plan.drop_height),
                                   args.repeat)
    depths = one.final_depth[np.isfinite(one.final_depth)]
    miss = abs(float(np.quantile(depths, 0.1)) - 35.0)
    print(f"banded plan, target 35 m at 90 %, {uncertain.uncertainty_samples} samples: "
          f"H = {plan.drop_height:.3f} m, {plan.evaluations} band evaluations (most on a "
          f"512-sample prefix), wall {wall:.3f} s, cpu {cpu:.3f} s "
          f"({'meets' if wall <= TARGET_S else 'misses'} the {TARGET_S:g} s target)")
    print(f"one predict_band from the planned height: wall {one_wall:.3f} s, cpu "
          f"{one_cpu:.3f} s; plan / band = {wall / one_wall:.1f}x; P10 there "
          f"{np.quantile(depths, 0.1):.4f} m (miss {miss * 100:.3f} cm)")
    status |= miss > 0.01
    return int(status)


if __name__ == "__main__":
    sys.exit(main())
