#!/usr/bin/env python3
# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Write the bundled synthetic field, data/synthetic_field/: four recorded drops.

Synthetic: each drop is the project's drop simulator (``anchor_predictor.sim.drop``) on
a TRUE seabed and anchor that differ from the site file (data/synthetic_field/site.yaml,
the bundled config/params.yaml's values) by tens of percent, recorded as the node's
sensor inputs (``/drop_height``, ``/speed``; no ``/soil`` message) in mcap bags labelled
synthetic in their metadata, with a surveyed tip embedment (the true final depth plus a
0.2 m survey error, rounded to 0.1 m) in embedments.csv and the README. Deterministic.
``--model-kind`` makes the drops under another model of the schema (``model.kind``, e.g.
``bearing_friction``; the bundled field is the default model's): the truth's model, while
the site file keeps the bundled one's.

    .venv/bin/python scripts/make_synthetic_field.py [--out data/synthetic_field] [--force]
                                                      [--model-kind KIND]
"""

from __future__ import annotations

import argparse
import csv
import json
import shutil
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from anchor_predictor.calibration.synthetic import SENSORS, write_drop_bag  # noqa: E402
from anchor_predictor.parameter_files import default_params_path, load_parameters  # noqa: E402
from anchor_predictor.physics.schema.entries import SPECS  # noqa: E402
from anchor_predictor.physics.schema.specs import ParameterError  # noqa: E402

# The truth of the field (the site file says strength scale 1, 0.2, 0.4, 0.7).
TRUTH = {"soil.strength_scale": 1.3, "soil.rate_parameter": 0.15,
         "soil.adhesion_factor": 0.3, "anchor.drag_coefficient": 0.9}
DROPS = [("drop1", 20.0, 11), ("drop2", 45.0, 12), ("drop3", 30.0, 13), ("drop4", 35.0, 14)]
SURVEY_NOISE = 0.2   # m
SURVEY_SEED = 2026
START_NS = 1_780_000_000_000_000_000

README = """\
# Synthetic field: four recorded drops (synthetic)

**Synthetic data.** Not field recordings: made by `scripts/make_synthetic_field.py` with
the project's drop simulator (`anchor_predictor.sim.drop`); the bag metadata says so
(`custom_data: synthetic: 'true'`). For `anchor-calibrate` examples and `make
calibrate-demo` (docs/calibration.md).

The site file is `site.yaml` (the bundled config/params.yaml's model values). The true
seabed and anchor of the field differ from it by tens of percent:

| parameter | site file | truth |
|---|---|---|
{truth_rows}

Each bag holds the node's sensor inputs as `ros2 bag record` would (mcap): `/drop_height`
(altimeter {altimeter_rate:g} Hz, noise {altimeter_noise:g} m, silent below the mudline)
and `/speed` (IMU {imu_rate:g} Hz, noise {speed_noise:g} m/s plus drift {speed_drift:g}
m/s/sqrt(s)); no `/soil` message. The anchor hangs {hang_time:g} s heaving
{heave_amplitude:g} m before the release.

| drop | drop height (m) | true impact speed (m/s) | true final depth (m) | surveyed (m) |
|---|---|---|---|---|
{drop_rows}

The surveyed embedments (true final depth + {survey:g} m survey error, rounded to 0.1 m)
are in `embedments.csv`. Calibrate on the first three and predict the fourth:

```bash
anchor-calibrate --params-file {folder}/site.yaml \\
  --fit soil.strength_scale soil.rate_parameter soil.adhesion_factor anchor.drag_coefficient \\
{drop_args}
  --out /tmp/calibrated.yaml --plot /tmp/calibration.png --loo
```
"""


# The site investigation's spread of the parameters the field calibrates: the prior of
# anchor-calibrate (docs/calibration.md); the truth lies within about one SD of it.
SITE_PRIOR = """\
    uncertainty:              # the site investigation's spread: anchor-calibrate's prior
      parameters: [soil.strength_scale, soil.rate_parameter, soil.adhesion_factor,
                   anchor.drag_coefficient]
      cov: [0.25, 0.25, 0.25, 0.25]   # lognormal CoV of each (docs/calibration.md)
"""


def truth_values(model_kind: str | None = None) -> dict:
    """Return the field's true values: TRUTH, under ``model_kind`` when one is given."""
    return dict(TRUTH) if model_kind is None else {**TRUTH, "model.kind": model_kind}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "data" / "synthetic_field")
    parser.add_argument("--force", action="store_true", help="replace existing bags")
    parser.add_argument("--model-kind", metavar="KIND",
                        help="the truth's model.kind (default: the site file's)")
    args = parser.parse_args(argv)
    site = load_parameters(default_params_path())
    true_values = truth_values(args.model_kind)
    try:
        truth = site.updated(true_values)
    except ParameterError as exc:
        parser.error(str(exc))
    args.out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(default_params_path(), args.out / "site.yaml")
    with open(args.out / "site.yaml", "a", encoding="utf-8") as f:
        f.write(SITE_PRIOR)
    rng = np.random.default_rng(SURVEY_SEED)
    rows = []
    for i, (name, height, seed) in enumerate(DROPS):
        custom = {"synthetic": "true",
                  "description": "Synthetic anchor installation from anchor_predictor's "
                                 "drop simulator (scripts/make_synthetic_field.py); not a "
                                 "field record.",
                  "generator": "anchor_predictor.sim.drop.simulate_drop",
                  "simulation": json.dumps(dict(SENSORS, drop_height=height, seed=seed),
                                           sort_keys=True),
                  "truth": json.dumps(true_values, sort_keys=True)}
        drop = write_drop_bag(truth, height, args.out / name, seed=seed, force=args.force,
                              custom_data=custom, sensors=dict(SENSORS, start_ns=START_NS
                                                               + i * 3_600_000_000_000))
        surveyed = round(drop.final_depth + rng.normal(0.0, SURVEY_NOISE), 1)
        rows.append((name, height, drop.impact_speed, drop.final_depth, surveyed))
    with open(args.out / "embedments.csv", "w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(["bag", "drop_height_m", "surveyed_embedment_m"])
        for name, height, _, _, surveyed in rows:
            writer.writerow([name, f"{height:g}", f"{surveyed:.1f}"])
    truth_rows = "\n".join(f"| `{n}` ({SPECS[n].unit or '-'}) | {site[n]:g} | {v:g} |"
                           if not isinstance(v, str) else f"| `{n}` | {site[n]} | {v} |"
                           for n, v in true_values.items())
    drop_rows = "\n".join(f"| {n} | {h:g} | {u:.3f} | {d:.3f} | {s:.1f} |"
                          for n, h, u, d, s in rows)
    out = args.out.resolve()
    folder = out.relative_to(ROOT) if out.is_relative_to(ROOT) else out
    drop_args = "\n".join(f"  --drop {folder}/{n}={s:.1f} \\"
                          for n, _, _, _, s in rows[:3])
    (args.out / "README.md").write_text(README.format(
        truth_rows=truth_rows, drop_rows=drop_rows, drop_args=drop_args, folder=folder,
        survey=SURVEY_NOISE, **SENSORS), encoding="utf-8")
    size = sum(p.stat().st_size for p in args.out.rglob("*") if p.is_file())
    print(f"wrote {args.out}: {len(rows)} drops, {size / 1024:.0f} KiB")
    for row in rows:
        print("  %s: H %.0f m, impact %.3f m/s, final %.3f m, surveyed %.1f m" % row)
    return 0


if __name__ == "__main__":
    sys.exit(main())
