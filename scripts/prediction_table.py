#!/usr/bin/env python3
# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
A table of predictions, bit for bit, through the public facade only (``anchor_predictor.model``).

Written before a change that must not move a number (a refactoring: docs/contributing.md)
and compared after it: every bundled parameter file, both soil models, with and without a
site's uncertainty, from starts in the water, at the mudline and in the soil; the final
depth, time to rest and maximum speed as exact hex floats and the profiles, bands and
plans as SHA-256 digests of their arrays.

    python scripts/prediction_table.py --write table.json     # before
    python scripts/prediction_table.py --compare table.json   # after: exit 1 on any change
"""

from __future__ import annotations

import argparse
import hashlib
import json
import pathlib
import sys

import numpy as np

from anchor_predictor.model import load_parameters, plan_drop, predict, predict_band

ROOT = pathlib.Path(__file__).resolve().parent.parent
FILES = ["config/params.yaml"] + sorted(
    str(p.relative_to(ROOT)) for p in (ROOT / "config" / "scenarios").glob("*.yaml"))
VARIANTS = {"as_given": {}, "bearing_friction": {"model.kind": "bearing_friction"},
            "log10_rate": {"soil.rate_law": "log10"}}
# For the files without one: the band's three usual sources, on few samples.
UNCERTAIN = {"uncertainty.parameters": ["soil.strength_scale", "soil.rate_parameter",
                                        "soil.adhesion_factor"],
             "uncertainty.cov": [0.25, 0.3, 0.2], "uncertainty.samples": 1024}
STARTS = [{"impact_speed": 5.0}, {"impact_speed": 15.0}, {"impact_speed": 28.0},
          {"drop_height": 10.0}, {"drop_height": 40.0},
          {"drop_height": 12.0, "speed": 18.0}, {"tip_depth": 2.0, "speed": 15.0},
          {"tip_depth": 25.0, "speed": 6.0}]


def _digest(*arrays) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(np.asarray(a, float)).tobytes())
    return h.hexdigest()[:24]


def _hex(x) -> str | None:
    return None if x is None else float(x).hex()


def _outcome(call):
    """Return what a call gives, or its error's class and text (an error is a result too)."""
    try:
        return call()
    except Exception as error:  # noqa: B902 - the refusal itself is part of the table
        return {"error": f"{type(error).__name__}: {error}"}


def table() -> dict:
    """Return every row of the table, keyed by file, variant and start."""
    rows = {}
    for name in FILES:
        base = load_parameters(ROOT / name)
        for variant, change in VARIANTS.items():
            params = base.updated(change)
            for start in STARTS:
                key = f"{name}|{variant}|{json.dumps(start, sort_keys=True)}"
                rows[key] = _outcome(lambda: _prediction_row(params, start))
            uncertain = params if params.uncertainty_parameters else params.updated(UNCERTAIN)
            rows[f"{name}|{variant}|band"] = _outcome(
                lambda: _band_row(predict_band(uncertain, drop_height=20.0)))
            # A target deeper than a mudline start reaches: the plan searches a height.
            target = _outcome(lambda: predict(params, drop_height=10.0).final_depth + 3.0)
            rows[f"{name}|{variant}|plan"] = _outcome(
                lambda: _plan_row(plan_drop(uncertain, target_depth=target, confidence=0.9)))
    return rows


def _prediction_row(params, start) -> dict:
    r = predict(params, **start)
    return {"final_depth": _hex(r.final_depth), "time_to_rest": _hex(r.time_to_rest),
            "max_speed": _hex(r.max_speed), "impact_speed": _hex(r.impact_speed),
            "beyond_profile": r.beyond_profile,
            "profile": _digest(r.time, r.depth, r.speed, r.profile.acceleration)}


def _band_row(b) -> dict:
    return {"p10": _hex(b.final_depth_p10), "p50": _hex(b.final_depth_p50),
            "p90": _hex(b.final_depth_p90), "failed": b.failed,
            "samples": _digest(b.final_depth, b.time_to_rest),
            "speed_band": _digest(b.depth_grid, b.speed_p10, b.speed_p50, b.speed_p90),
            "tornado": [[t.parameter, _hex(t.low_value), _hex(t.high_value), _hex(t.depth_at_low),
                         _hex(t.depth_at_high)] for t in b.tornado]}


def _plan_row(plan) -> dict:
    return {"drop_height": _hex(plan.drop_height), "reachable": plan.reachable,
            "max_reachable_depth": _hex(plan.max_reachable_depth)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--write", type=pathlib.Path)
    group.add_argument("--compare", type=pathlib.Path)
    args = parser.parse_args(argv)
    rows = table()
    if args.write:
        args.write.write_text(json.dumps(rows, indent=1, sort_keys=True) + "\n")
        print(f"{len(rows)} rows written to {args.write}")
        return 0
    before = json.loads(args.compare.read_text())
    changed = sorted(k for k in before.keys() | rows.keys() if before.get(k) != rows.get(k))
    for key in changed:
        print(f"changed: {key}\n  before {before.get(key)}\n  after  {rows.get(key)}")
    print(f"{len(rows)} rows, {len(changed)} changed")
    return 1 if changed else 0


if __name__ == "__main__":
    sys.exit(main())
