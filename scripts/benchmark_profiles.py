#!/usr/bin/env python3
# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Speed of site-profile predictions against linear-profile ones, in the same run.

On the bundled config/params.yaml anchor (Sharma 2019 Figure 3), a prediction from the
mudline at 20 m/s to rest:

* linear: the bundled linear strength profile;
* profile: a 20-point site profile to 60 m (strength and density varying, kinks at
  every point).

Each is timed twice: with the table build included (``Predictor(params)`` from nothing,
the geometry cache cleared, then ``predict``: what a new parameter set costs) and
excluded (``predict`` on a built Predictor). Medians of many repetitions of the
process's CPU time (not wall time: the machine is shared), the garbage collector
paused. Targets (docs/site_profiles.md): profile / linear <= 2 with the build, <= 1.5
without; reported as met or missed, not asserted (machine dependent).

    python scripts/benchmark_profiles.py [--repeat N]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from bench_common import timed_runs

from anchor_predictor.model import load_parameters
from anchor_predictor.parameter_files import default_params_path
from anchor_predictor.physics.models.sharma2019 import resistance
from anchor_predictor.physics.prediction.predictor import Predictor

IMPACT_SPEED = 20.0
TARGET_COLD = 2.0
TARGET_WARM = 1.5


def site_profile(params, points: int = 20, bottom: float = 60.0):
    """
    Return a 20-point site profile with layered wiggles.

    The strength wiggles about the linear one; the density grows with depth.
    """
    depth = np.linspace(0.0, bottom, points)
    strength = 2000.0 + 1500.0 * depth + 3000.0 * np.sin(depth / 3.0) ** 2
    density = 1600.0 + 6.0 * depth
    return params.updated({"soil.profile_depth": depth.tolist(),
                           "soil.profile_strength": strength.tolist(),
                           "soil.profile_density": density.tolist()})


def median(call, repeat: int) -> float:
    """Return the median CPU time (s) of ``call()`` after 5 untimed calls."""
    return statistics.median(timed_runs(call, repeat, 5, clock=time.process_time))


def cold(params):
    def call():
        resistance.geometry_table.cache_clear()
        Predictor(params).predict(impact_speed=IMPACT_SPEED)
    return call


def build_only(params):
    def call():
        resistance.geometry_table.cache_clear()
        Predictor(params)
    return call


def warm(params):
    predictor = Predictor(params)
    return lambda: predictor.predict(impact_speed=IMPACT_SPEED)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().split("\n")[0])
    parser.add_argument("--repeat", type=int, default=200)
    args = parser.parse_args()
    linear = load_parameters(default_params_path())
    profile = site_profile(linear)
    rows = {}
    for name, params in (("linear", linear), ("profile", profile)):
        rows[name] = (median(cold(params), args.repeat), median(build_only(params), args.repeat),
                      median(warm(params), args.repeat),
                      Predictor(params).predict(impact_speed=IMPACT_SPEED).final_depth)
    print(f"prediction to rest from the mudline at {IMPACT_SPEED:g} m/s, medians of "
          f"{args.repeat}")
    print(f"{'':10} {'build+predict ms':>17} {'build ms':>9} {'predict ms':>11} "
          f"{'final depth m':>14}")
    for name, (c, b, w, depth) in rows.items():
        print(f"{name:10} {c * 1e3:17.3f} {b * 1e3:9.3f} {w * 1e3:11.3f} {depth:14.3f}")
    cold_ratio = rows["profile"][0] / rows["linear"][0]
    warm_ratio = rows["profile"][2] / rows["linear"][2]
    print(f"profile / linear, build included: {cold_ratio:.2f} (target <= {TARGET_COLD:g}: "
          f"{'met' if cold_ratio <= TARGET_COLD else 'MISSED'})")
    print(f"profile / linear, tables built:   {warm_ratio:.2f} (target <= {TARGET_WARM:g}: "
          f"{'met' if warm_ratio <= TARGET_WARM else 'MISSED'})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
