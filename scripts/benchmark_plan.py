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

Then one row per profile (issue 31, item 11: at most 10 s for a 90 % plan on every
bundled and shared profile): every bundled parameter file (config/params.yaml,
config/scenarios/*.yaml, data/*/site.yaml; the three usual varied parameters added where
a file has no uncertainty.* block) and every profile ``anchor-profile`` makes of the
shared AGS4 files (--ags-dir, default /work/shared/data/ags, left out with a line saying
so where it is absent: the CPT files with N_kt 15, every location of the direct
records), under the Figure 3 anchor of figure3_uncertain.yaml and under
the finned DPA (finned_dpa.yaml with strength scale, adhesion and rate parameter varied,
cov 0.3, 0.2, 0.3); each target (--targets, default 15 and 35 m) at 90 %, once, from
cold tables. The row gives the plan's height (or "unreachable"), its evaluations, wall
and CPU time; a D_q at the plan more than 5 mm off the target range is a miss (exit 1).

With --node, instead: the node's plan (its child process, as tracking/band_process.py
runs it) after each soil message of a burst, one message per shared profile.

    python scripts/benchmark_plan.py [--repeat N] [--profiles-only] [--targets D ...]
        [--only LABEL ...]
    python scripts/benchmark_plan.py --node [--targets D]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from anchor_predictor.model import load_parameters, plan_drop, predict, predict_band
from anchor_predictor.parameter_files import read_parameter_file
from anchor_predictor.physics.schema.parameters import Parameters
from anchor_predictor.physics.studies import band

REPO = Path(__file__).resolve().parent.parent
TARGET_S = 2.0
PROFILE_TARGET_S = 10.0
AGS_DIR = Path("/work/shared/data/ags")
THREE = {"uncertainty.parameters": ["soil.strength_scale", "soil.rate_parameter",
                                    "soil.adhesion_factor"],
         "uncertainty.cov": [0.25, 0.3, 0.2]}
DPA = {"uncertainty.parameters": ["soil.strength_scale", "soil.adhesion_factor",
                                  "soil.rate_parameter"],
       "uncertainty.cov": [0.3, 0.2, 0.3]}
# anchor-profile's options per shared file: the CPT with N_kt 15 (no density in the
# files: 1800 kg/m3; simplified to the 1000 points a profile holds at most: fewer change
# the strength integral by more than rule P2's 1 % in some metre), the direct records at
# each location. Where the data start below the mudline, with --top carry.
CPT = ["--nkt", "15", "--density", "1800", "--max-points", "1000"]
DIRECT = {"Hindley_Mill_Embankment_FRA01.ags": [f"WS{i:02d}" for i in range(1, 13)],
          "Docklands_Light_Railway_Woolwich_Extension.ags": [
              "IT301", "BH101", "BH102", "BH103", "BH107", "BH109", "BH110", "BH111",
              "BH303"]}


def shared_profiles(folder: Path) -> list[tuple[str, dict]]:
    """Return (name, soil.profile_* entries) of every profile anchor-profile makes there."""
    from anchor_predictor.cli import profile as profile_cli
    runs = [(path.stem[:15], ["--ags4", str(path)] + CPT)
            for path in sorted(folder.glob("N6016_*.ags"))]
    runs += [(location, ["--ags4", str(folder / name), "--direct", "--location", location])
             for name, locations in DIRECT.items() if (folder / name).is_file()
             for location in locations]
    profiles = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in runs:
            out = Path(tmp) / f"{name}.yaml"
            with contextlib.redirect_stderr(io.StringIO()):
                status = profile_cli.main(args + ["-o", str(out)])
                if status != 0:     # data from below the mudline: the top carried up
                    status = profile_cli.main(args + ["--top", "carry", "-o", str(out)])
            if status == 0:
                profiles.append((name, read_parameter_file(out)))
            else:
                print(f"{name}: anchor-profile exit {status}, left out")
    return profiles


# The depth to which the profiles' strength is taken as known (m): below every target.
EXTRAPOLATED_DEPTH_M = 1000.0


def profile_cases(folder: Path) -> list[tuple[str, Parameters]]:
    """Return (label, parameters) of every bundled file and shared profile."""
    cases = []
    for path in [REPO / "config" / "params.yaml"] + sorted(
            (REPO / "config" / "scenarios").glob("*.yaml")) + sorted(
            (REPO / "data").glob("*/site.yaml")):
        params = load_parameters(path)
        if not params.uncertainty_parameters:
            params = params.updated(THREE)
        cases.append((path.name, params))
    anchors = {"fig3": load_parameters(REPO / "config" / "scenarios" /
                                       "figure3_uncertain.yaml"),
               "dpa": load_parameters(REPO / "config" / "scenarios" /
                                      "finned_dpa.yaml").updated(DPA)}
    if not folder.is_dir():
        print(f"{folder}: no such folder, the shared profiles left out")
    for name, fragment in shared_profiles(folder) if folder.is_dir() else ():
        for anchor, params in anchors.items():
            cases.append((f"{name} {anchor}", params.updated(fragment)))
    return cases


def profile_rows(folder: Path, targets, only=None) -> int:
    """
    Print one row per profile and target; return 1 if a plan misses its target.

    ``only``: the labels to keep (e.g. "WS12 fig3"), all when None.
    """
    print(f"90 % plans per profile (target <= {PROFILE_TARGET_S:g} s; load average "
          f"{os.getloadavg()[0]:.1f}):")
    status, worst = 0, 0.0
    for label, params in profile_cases(folder):
        if only is not None and label not in only:
            continue
        # The plan's cost on the strength extrapolated below a profile's last point: a
        # banded target beyond the site data is refused otherwise (docs/uncertainty.md).
        params = params.updated({"uncertainty.data_depth": EXTRAPOLATED_DEPTH_M})
        for target in targets:
            band.ensemble_for.cache_clear()
            w, c = time.perf_counter(), time.process_time()
            plan = plan_drop(params, target, 0.9)
            wall, cpu = time.perf_counter() - w, time.process_time() - c
            worst = max(worst, wall)
            if plan.reachable:
                what = f"H = {plan.drop_height:9.3f} m, D_q {plan.quantile_depth:.4f} m"
                # The promise: at or below the target by no more than 5 mm.
                miss = not (target <= plan.quantile_depth <= target + 0.005
                            or plan.mudline_release_suffices)
                status |= miss
                what += " MISS" if miss else ""
            else:
                what = f"unreachable (deepest {plan.max_reachable_depth:.2f} m)"
            print(f"  {label:34} {target:5g} m: {what}; {plan.evaluations:3d} evaluations, "
                  f"wall {wall:6.2f} s, cpu {cpu:6.2f} s"
                  f"{'' if wall <= PROFILE_TARGET_S else '  (over the target)'}", flush=True)
    print(f"slowest plan: {worst:.2f} s wall ({'meets' if worst <= PROFILE_TARGET_S else 'misses'}"
          f" the {PROFILE_TARGET_S:g} s target)")
    return status


def node_burst(folder: Path, target: float) -> None:
    """
    Print the node's plan after each soil message of a burst, through its library path.

    The node (tracking/plan.py) hands a PlanRequest to its child process
    (tracking/band_process.py, nice 19, ensembles cached across requests) whenever the
    soil changes; here one soil message per shared profile, the finned DPA's 90 % plan.
    """
    from anchor_predictor.tracking.band_process import BandProcess
    from anchor_predictor.tracking.plan import PlanRequest
    if not folder.is_dir():
        print(f"{folder}: no such folder, no soil messages to send")
        return
    dpa = load_parameters(REPO / "config" / "scenarios" / "finned_dpa.yaml").updated(DPA)
    child, worst = BandProcess(), 0.0
    try:
        for seq, (name, fragment) in enumerate(shared_profiles(folder)):
            w, c = time.perf_counter(), _child_cpu(child)
            # On the strength extrapolated below the profile, as the rows above (a
            # banded target beyond the site data is refused otherwise, issue 32).
            params = dpa.updated(fragment).updated(
                {"uncertainty.data_depth": EXTRAPOLATED_DEPTH_M})
            done = child.compute(PlanRequest(seq, params, target, 0.9))
            wall, cpu = time.perf_counter() - w, _child_cpu(child) - c
            worst = max(worst, done.compute_s)
            height = "failed: " + done.error if done.plan is None else (
                f"H = {done.plan.drop_height:9.3f} m" if done.plan.reachable
                else "unreachable")
            print(f"  node plan after soil {name:16} {target:g} m: {height}; in the child "
                  f"{done.compute_s * 1e3:8.0f} ms (its CPU {cpu * 1e3:7.0f} ms), round "
                  f"trip {wall * 1e3:8.0f} ms; load average {os.getloadavg()[0]:.1f}",
                  flush=True)
    finally:
        child.close()
    print(f"slowest node plan: {worst * 1e3:.0f} ms")


def _child_cpu(child) -> float:
    """Return the CPU seconds (user + system) the band process has used (0 before it starts)."""
    proc = getattr(child, "_proc", None)
    if proc is None:
        return 0.0
    fields = Path(f"/proc/{proc.pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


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
    parser.add_argument("--profiles-only", action="store_true",
                        help="only the rows per profile")
    parser.add_argument("--targets", type=float, nargs="+", default=[15.0, 35.0])
    parser.add_argument("--ags-dir", type=Path, default=AGS_DIR)
    parser.add_argument("--only", nargs="+", metavar="LABEL",
                        help="only these rows per profile, by label (e.g. 'WS12 fig3', "
                        "'WS11 dpa', 'params.yaml'); implies --profiles-only")
    parser.add_argument("--node", action="store_true",
                        help="only the node's plans, one per shared profile as a soil message")
    args = parser.parse_args()
    if args.node:
        node_burst(args.ags_dir, args.targets[0])
        return 0
    if args.profiles_only or args.only:
        return profile_rows(args.ags_dir, args.targets, args.only)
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
    status |= profile_rows(args.ags_dir, args.targets)
    return int(status)


if __name__ == "__main__":
    sys.exit(main())
