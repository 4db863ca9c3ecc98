#!/usr/bin/env python3
# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Speed of anchor-calibrate on the bundled synthetic field.

4 recorded drops, 3 fitted parameters, from the bags (offline replay through the node's tracker)
to the estimates and their errors; the requirement is under 30 s on 2 cores. And a --table of
7 surveyed embedments (final depths only, drop heights 5-320 m), 2 fitted parameters, with its
leave-one-out (7 refits). Printed, never asserted.

    .venv/bin/python scripts/benchmark_calibration.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import csv
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from anchor_predictor.calibration import fit, leave_one_out, record_from_bag  # noqa: E402
from anchor_predictor.calibration.synthetic import table_records  # noqa: E402
from anchor_predictor.tracking import load_config  # noqa: E402

FIELD = ROOT / "data" / "synthetic_field"
# A 3-parameter subset of the field's four: the adhesion factor stays at the site value
# (the estimates absorb it); this measures speed, not accuracy.
FIT = ["soil.strength_scale", "soil.rate_parameter", "anchor.drag_coefficient"]
LIMIT_S = 30.0
TABLE_FIT = ["soil.strength_scale", "soil.adhesion_factor"]
TABLE_HEIGHTS = (5.0, 10.0, 20.0, 40.0, 80.0, 160.0, 320.0)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    with open(FIELD / "embedments.csv", encoding="utf-8") as f:
        surveyed = {r["bag"]: float(r["surveyed_embedment_m"]) for r in csv.DictReader(f)}
    params, settings, _ = load_config(FIELD / "site.yaml")
    rows = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        records = [record_from_bag(FIELD / name, params, settings, surveyed[name])
                   for name in sorted(surveyed)]
        t1 = time.perf_counter()
        result = fit(params, records, FIT)
        t2 = time.perf_counter()
        rows.append((t1 - t0, t2 - t1, t2 - t0, result.evaluations))
    read, solve, total, evals = (statistics.median(c) for c in zip(*rows))
    print(f"calibration on {len(surveyed)} drops, {len(FIT)} fitted parameters "
          f"({', '.join(FIT)}), {os.cpu_count()} CPUs visible, median of {args.repeat}:")
    print(f"  read bags through the tracker {read:6.2f} s")
    print(f"  fit ({evals:.0f} model evaluations)  {solve:6.2f} s "
          f"({1e3 * solve / evals / len(surveyed):.1f} ms per drop prediction)")
    print(f"  total                         {total:6.2f} s "
          f"({'under' if total < LIMIT_S else 'OVER'} the {LIMIT_S:g} s requirement)")
    print("  estimates: " + ", ".join(f"{n} = {result.estimate[n]:.4g} +/- "
                                      f"{result.standard_error[n]:.2g}" for n in FIT))
    table_benchmark(params, args.repeat)
    return 0


def table_benchmark(params, repeat: int) -> None:
    """Time a fit and its leave-one-out on a table of final depths (printed)."""
    truth = params.updated({"soil.strength_scale": 1.3, "soil.adhesion_factor": 0.3})
    records, _ = table_records(truth, TABLE_HEIGHTS, seed=3)
    rows = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fit(params, records, TABLE_FIT)
        t1 = time.perf_counter()
        leave_one_out(params, records, TABLE_FIT)
        rows.append((t1 - t0, time.perf_counter() - t1, result.evaluations))
    solve, loo, evals = (statistics.median(c) for c in zip(*rows))
    print(f"table of {len(records)} final depths, {len(TABLE_FIT)} fitted parameters, "
          f"median of {repeat}:")
    print(f"  fit ({evals:.0f} model evaluations)  {solve:6.2f} s "
          f"({1e3 * solve / evals / len(records):.1f} ms per drop prediction)")
    print(f"  leave-one-out ({len(records)} refits)  {loo:6.2f} s")


if __name__ == "__main__":
    sys.exit(main())
