# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""The replay's CSV files and its text summary."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Sequence, TextIO, cast

from anchor_predictor.physics.anchor.embedment import embedment_record
from anchor_predictor.physics.prediction.predictor import Prediction
from anchor_predictor.physics.soil.profile import extrapolation_note
from anchor_predictor.stamps import NS_PER_S

from .offline import Problem, Record, ReplayRun
from .soil_series import soil_series

# How many individual problems the summary lists before it only counts.
LIST_LIMIT = 12


PREDICTION_COLUMNS = ("bag_time_s", "bag_time_ns", "stamp_ns", "trigger", "source",
                      "drop_height_m", "tip_depth_m", "speed_m_s", "final_depth_m",
                      "top_depth_m", "padeye_depth_m", "impact_speed_m_s", "time_to_impact_s",
                      "time_to_rest_s", "error")


def _cell(value) -> str:
    return "" if value is None else repr(value)


def write_csv(path: str | Path, run: ReplayRun) -> list[Path]:
    """
    Write the predictions as CSV, one row per prediction; return the files written.

    One row per prediction (``PREDICTION_COLUMNS``; bag time from the bag's start;
    ``source`` altimeter or dead reckoning; a state in the soil has ``tip_depth_m`` and
    no ``drop_height_m``, and its prediction no impact speed or time to impact;
    ``top_depth_m`` and ``padeye_depth_m`` are the final state's, the padeye's empty
    without ``anchor.padeye_offset``);
    where the recording measured speed after impact, also ``<stem>_speed_depth.csv``
    (depth, measured and predicted downward speed). Returns the files written.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as handle:
        out = csv.writer(handle)
        out.writerow(PREDICTION_COLUMNS)
        for r in run.records:
            p, q = r.prediction, r.request
            # The final state's, with the parameters of the prediction (issue 17).
            top, padeye = embedment_record(q.params,
                                           None if p is None else p.final_depth).values()
            out.writerow([f"{(r.bag_time_ns - run.start_ns) / NS_PER_S:.6f}", r.bag_time_ns,
                          q.stamp_ns, q.trigger, q.source, _cell(q.drop_height),
                          _cell(q.tip_depth), repr(q.speed),
                          _cell(p and p.final_depth), _cell(top), _cell(padeye),
                          _cell(p and p.impact_speed),
                          _cell(p and p.time_to_impact), _cell(p and p.time_to_rest),
                          r.error])
    written = [path]
    series = soil_series(run)
    if series is not None:
        second = path.with_name(path.stem + "_speed_depth.csv")
        with second.open("w", newline="", encoding="utf-8") as handle:
            out = csv.writer(handle)
            out.writerow(("bag_time_s", "depth_m", "measured_speed_m_s",
                          "predicted_speed_m_s"))
            for row in zip(series.time_s, series.depth_m, series.measured_speed_m_s,
                           series.predicted_speed_m_s):
                out.writerow([f"{row[0]:.6f}"] + [repr(float(v)) for v in row[1:]])
        written.append(second)
    return written


def _list(title: str, problems: Sequence[Problem], stream: TextIO) -> None:
    if not problems:
        return
    stream.write(f"{title}: {len(problems)}\n")
    for p in problems[:LIST_LIMIT]:
        stream.write(f"  {p.where}: {p.reason}\n")
    if len(problems) > LIST_LIMIT:
        stream.write(f"  ... and {len(problems) - LIST_LIMIT} more\n")


def _write_prediction(title: str, record: Record, run: ReplayRun, out: TextIO) -> None:
    # Called with run.final and the like: records with a prediction.
    p, q = cast(Prediction, record.prediction), record.request
    if q.in_soil:
        state = f"tip {q.tip_depth:.3f} m below the mudline by dead reckoning"
        result = f"rest in {p.time_to_rest:.3f} s"
    else:
        state = f"height {q.drop_height:.3f} m"
        result = (f"impact speed {p.impact_speed:.3f} m/s, impact in "
                  f"{p.time_to_impact:.3f} s, rest in {p.time_to_rest:.3f} s")
    out.write(f"{title} (from the state stamped "
              f"{(q.stamp_ns - run.start_ns) / NS_PER_S:.3f} s into the bag: {state}, "
              f"downward speed {q.speed:.3f} m/s):\n"
              f"  final tip depth {p.final_depth:.3f} m, {result}\n")
    if p.beyond_profile:
        held = extrapolation_note(q.params, float(p.final_depth))
        out.write("  WARNING: the final depth is below the last point of the site profile; "
                  "the strength there is extrapolated" + (f": {held}" if held else "") + "\n")


def print_summary(run: ReplayRun, out: TextIO, params_path: str | Path) -> None:
    read = ", ".join(f"{t} {n}" for t, n in run.inputs_read.items())
    duration = max(run.end_ns - run.start_ns, 0) / NS_PER_S
    out.write(f"{run.bag} ({run.storage}, {duration:.3f} s); parameters {params_path}\n")
    out.write(f"inputs read: {sum(run.inputs_read.values())} ({read})\n")
    failed = len(run.records) - len(run.predictions)
    out.write(f"predictions {'written' if run.outputs_written else 'made'}: "
              f"{len(run.predictions)}"
              + (f" (and {failed} states the model refused)" if failed else "") + "\n")
    _list("rejected inputs", run.rejected, out)
    _list("skipped messages", run.skipped, out)
    _list("out-of-order inputs ignored", run.ignored, out)
    _list("input resets", run.resets, out)
    for r in [r for r in run.records if r.prediction is None][:LIST_LIMIT]:
        out.write(f"  no prediction at bag time {r.bag_time_ns}: {r.error}\n")
    if run.outputs_written:
        out.write("outputs: " + ", ".join(f"{t} {n}" for t, n in
                                          run.outputs_written.items()) + "\n")
    final = run.final
    if final is None:
        out.write("final prediction: none\n")
        return
    _write_prediction("final prediction", final, run, out)
    if final.request.in_soil:
        above = [r for r in run.predictions if not r.request.in_soil]
        if above:
            _write_prediction("last prediction above the mudline", above[-1], run, out)
    series = soil_series(run)
    if series is not None:
        out.write(f"measured after impact: {series.depth_m.size} speed samples in the "
                  f"clay; measured speed at the mudline {series.mudline_speed_m_s:.2f} "
                  f"m/s, tip at rest near {series.depth_m[-1]:.2f} m (integrated speed)\n")
