#!/usr/bin/env python3
# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Speed benchmark of the model: the project's solver against the straightforward one.

Times, on the bundled config/params.yaml anchor (Sharma 2019 Figure 3):

* the table build (``Predictor(params)``: geometry integrals and splines), once, cold;
* a full prediction from the mudline, ``predict(params, impact_speed=20.0)``, with the
  tables already built (median of many repetitions after a warm-up);
* the same prediction by ``anchor_predictor.physics.models.solve_reference`` (per-point
  quadrature at every right-hand-side call, scipy's solve_ivp), median of a few repetitions;
* a prediction from release, ``predict(params, drop_height=30.0)`` (fall plus
  penetration), and its ratio to the mudline start;
* the same anchor with four 10 m x 0.9 m x 5 cm fins at the tail (docs/model.md C12)
  against the finless one, CPU time, the two timed in alternating blocks in the same run;
* the bearing-friction model (``model.kind: bearing_friction``, docs/model.md C15): its
  prediction against the paper model's (CPU time, alternating blocks), its plain
  reference solver, their agreement, and the anchor's final depth under both models.

Prints the medians, the speed-up, and both final depths with their relative difference.
Exit status 1 if the two solvers' final depths differ by more than 1e-4 relative, for
either model (a correctness failure); speed targets (<= 1 ms, release <= 1.5x mudline,
finned <= 1.3x finless) are reported as met or missed but do not change the exit status,
since they depend on the machine. The speed-up over the reference solver is printed
without a target: issue 2's >= 300x was met (2290-2460x) against its scalar version,
which evaluated the integrands point by point; the vectorised one is ~20x faster
(docs/benchmarks.md, "Model"). Run with ``make bench``.

    python scripts/benchmark_model.py [--repeat N] [--direct-repeat N]
"""

from __future__ import annotations

import argparse
import platform
import statistics
import sys
import time

from bench_common import machine, timed_runs


from anchor_predictor.model import load_parameters, predict
from anchor_predictor.parameter_files import default_params_path
from anchor_predictor.physics.models import solve_reference
from anchor_predictor.physics.models.sharma2019 import resistance
from anchor_predictor.physics.prediction.predictor import Predictor, predictor

IMPACT_SPEED = 20.0      # m/s
DROP_HEIGHT = 30.0       # m, released at rest
AGREEMENT = 1e-4         # relative, final depth
TARGET_MEDIAN_S = 1e-3
TARGET_RELEASE_RATIO = 1.5
TARGET_FIN_RATIO = 1.3
# Four T-98-like fins on the Figure 3 anchor (issue 17), thickness assumed.
FINS = {"anchor.fin_count": 4, "anchor.fin_length": 10.0, "anchor.fin_span": 0.9,
        "anchor.fin_thickness": 0.05, "anchor.fin_offset": 5.3}


def median_time(call, repeat: int, warmup: int) -> float:
    """
    Median wall time of ``call()`` in seconds, after ``warmup`` untimed calls.

    The garbage collector is paused while timing so that a collection triggered by an
    earlier allocation does not land in one repetition and skew the spread.
    """
    return statistics.median(timed_runs(call, repeat, warmup))


def table_build_time(params, repeat: int = 5) -> float:
    """
    Return the median time (s) to build a Predictor from nothing.

    The geometry table's cache is cleared first, so this is what a new parameter set
    costs.
    """
    times = []
    for _ in range(repeat):
        resistance.geometry_table.cache_clear()
        start = time.perf_counter()
        Predictor(params)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def fin_cost(params, repeat: int) -> tuple[float, float]:
    """Return the median CPU times (s) of a finless and a finned prediction from the mudline."""
    return alternating_cpu(params, params.updated(FINS), repeat)


def alternating_cpu(first, second, repeat: int) -> tuple[float, float]:
    """
    Return the median CPU times (s) of a mudline prediction under two parameter sets.

    Timed in alternating blocks of 20, so that a change in the machine's load reaches
    both alike; each set's tables are built before any timing.
    """
    predictor(first)
    predictor(second)
    times = ([], [])
    for _ in range(max(1, repeat // 20)):
        for runs, p in zip(times, (first, second)):
            runs += timed_runs(lambda: predict(p, impact_speed=IMPACT_SPEED), 20, 2,
                               clock=time.process_time)
    return statistics.median(times[0]), statistics.median(times[1])


def bearing_friction(params, repeat: int, direct_repeat: int) -> float:
    """
    Print the bearing-friction model's timings, agreement and depth beside the paper's.

    Returns the relative difference of its fast and reference final depths.
    """
    other = params.updated({"model.kind": "bearing_friction"})
    paper_s, bf_s = alternating_cpu(params, other, repeat)
    direct_s = median_time(lambda: solve_reference(other, IMPACT_SPEED), direct_repeat,
                           warmup=0)
    fast = predict(other, impact_speed=IMPACT_SPEED)
    direct = solve_reference(other, IMPACT_SPEED)
    rel = abs(fast.final_depth - direct.final_depth) / direct.final_depth
    paper = predict(params, impact_speed=IMPACT_SPEED)
    bf_ms, paper_ms = bf_s * 1e3, paper_s * 1e3
    print()
    print(f"bearing_friction predict (CPU)           {bf_ms:9.3f} ms  "
          f"({bf_ms / paper_ms:.2f} x sharma2019's {paper_ms:.3f} ms)")
    print(f"bearing_friction reference solver        {direct_s * 1e3:9.1f} ms  "
          f"({direct.rhs_evaluations} right-hand sides)")
    print(f"bearing_friction final depth, predict    {fast.final_depth:.9f} m")
    print(f"bearing_friction final depth, reference  {direct.final_depth:.9f} m")
    print(f"relative difference                      {rel:.2e}   "
          f"required <= {AGREEMENT:g}: {verdict(rel <= AGREEMENT)}")
    print(f"final depth at {IMPACT_SPEED:g} m/s: sharma2019 {paper.final_depth:.3f} m, "
          f"bearing_friction {fast.final_depth:.3f} m "
          f"({fast.final_depth / paper.final_depth - 1.0:+.1%})")
    return rel


def verdict(ok: bool) -> str:
    return "met" if ok else "MISSED"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=200,
                        help="timed repetitions of predict (default 200)")
    parser.add_argument("--direct-repeat", type=int, default=3,
                        help="timed repetitions of the straightforward solver (default 3)")
    args = parser.parse_args(argv)

    params_path = default_params_path()
    params = load_parameters(params_path)
    print(f"anchor_predictor model benchmark  ({params_path})")
    print(f"{machine()}, {platform.platform()}")

    build = table_build_time(params)
    predictor(params)  # tables built and cached before any prediction is timed

    fast_s = median_time(lambda: predict(params, impact_speed=IMPACT_SPEED),
                         args.repeat, warmup=20)
    release_s = median_time(lambda: predict(params, drop_height=DROP_HEIGHT),
                            args.repeat, warmup=20)
    direct_s = median_time(lambda: solve_reference(params, IMPACT_SPEED),
                           args.direct_repeat, warmup=0)
    plain_cpu, fins_cpu = fin_cost(params, args.repeat)

    fast = predict(params, impact_speed=IMPACT_SPEED)
    direct = solve_reference(params, IMPACT_SPEED)
    rel = abs(fast.final_depth - direct.final_depth) / direct.final_depth
    speedup = direct_s / fast_s
    release_ratio = release_s / fast_s

    print()
    print(f"table build (Predictor, cold)            {build * 1e3:9.3f} ms")
    print(f"predict, impact_speed={IMPACT_SPEED:g} m/s        "
          f"{fast_s * 1e3:9.3f} ms  median of {args.repeat}   "
          f"target <= {TARGET_MEDIAN_S * 1e3:g} ms: {verdict(fast_s <= TARGET_MEDIAN_S)}")
    print(f"straightforward solver, same start       {direct_s * 1e3:9.1f} ms  median of "
          f"{args.direct_repeat} ({direct.rhs_evaluations} right-hand sides)")
    print(f"speed-up                                 {speedup:9.0f} x   "
          "(no target: issue 2's 300 x was against the scalar reference solver)")
    print(f"predict, drop_height={DROP_HEIGHT:g} m (release)    "
          f"{release_s * 1e3:9.3f} ms  median of {args.repeat}")
    print(f"release / mudline start                  {release_ratio:9.2f} x   "
          f"target <= {TARGET_RELEASE_RATIO:g} x: "
          f"{verdict(release_ratio <= TARGET_RELEASE_RATIO)}")
    fin_ratio = fins_cpu / plain_cpu
    print(f"predict with 4 fins / finless (CPU)      {fin_ratio:9.2f} x   "
          f"({fins_cpu * 1e3:.3f} / {plain_cpu * 1e3:.3f} ms) target <= "
          f"{TARGET_FIN_RATIO:g} x: {verdict(fin_ratio <= TARGET_FIN_RATIO)}")
    print()
    print(f"final depth, predict                     {fast.final_depth:.9f} m")
    print(f"final depth, straightforward             {direct.final_depth:.9f} m")
    print(f"relative difference                      {rel:.2e}   "
          f"required <= {AGREEMENT:g}: {verdict(rel <= AGREEMENT)}")
    rel = max(rel, bearing_friction(params, args.repeat, args.direct_repeat))
    if rel > AGREEMENT:
        print("FAIL: the two solvers disagree", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
