# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The figure of the finned DPA scenario: speed against depth with and without fins.

    python scripts/finned_dpa_figure.py [--params-file FILE] [--drop-height H] [--out PNG]

From config/scenarios/finned_dpa.yaml (default) released at rest H m above the mudline
(default 75 m, the Gjoa drop height): (a) downward speed against tip depth for the
anchor with its fins and the same anchor without them (anchor.fin_count = 0), (b) the
fins' share of the soil resistance along the path. The fins' force is computed here
from docs/model.md C12 with physics.anchor.fins and the body's rate factor (2.11) at each
sample's speed; the resistance is the profile's normal plus shear force, which holds
the fins' too. matplotlib as in plots/: the Agg canvas, no pyplot.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from anchor_predictor.model import load_parameters, predict  # noqa: E402
from anchor_predictor.physics.anchor.fins import Fins  # noqa: E402
from anchor_predictor.physics.soil.rate_law import rate_factor  # noqa: E402

SCENARIO = ROOT / "config" / "scenarios" / "finned_dpa.yaml"
OUT = ROOT / "docs" / "img" / "finned_dpa.png"
DPI = 130
# m; the two Gjoa DPAs' reported tip penetrations, "31 and 42 metres" (SINTEF 2009;
# docs/anchors.md), for comparison only: the scenario is not calibrated to them.
GJOA_PENETRATIONS = (31.0, 42.0)


def fin_share(params, result) -> tuple[np.ndarray, np.ndarray]:
    """
    Return the soil phase's tip depths (m) and the fins' share of the soil resistance.

    Share = R_f (F_b + F_s) / (normal + shear force of the profile), 0 where the
    resistance is 0 (at the impact instant).
    """
    pr = result.profile
    soil = pr.phase == "soil"
    depth, speed = pr.depth[soil], pr.speed[soil]
    bearing, shear = Fins.from_parameters(params).forces(depth)
    rf = rate_factor(speed, params.anchor_radius, params.soil_rate_parameter,
                     params.soil_reference_strain_rate, params.soil_rate_law)
    total = pr.normal_force[soil] + pr.shear_force[soil]
    fins = rf * (bearing + shear)
    share = np.divide(fins, total, out=np.zeros_like(total), where=total > 0.0)
    return depth, share


def predictions(params, drop_height: float):
    """Return the finned and the finless prediction from ``drop_height`` (m), at rest."""
    finless = params.updated({"anchor.fin_count": 0})
    return (predict(params, drop_height=drop_height),
            predict(finless, drop_height=drop_height))


def _draw_speed(ax, params, finned, finless) -> None:
    for result, label, colour in ((finned, f"{params.anchor_fin_count} fins", "tab:blue"),
                                  (finless, "no fins", "tab:orange")):
        pr = result.profile
        ax.plot(pr.speed, pr.depth, color=colour, lw=1.8,
                label=f"{label}: impact {result.impact_speed:.1f} m/s, rest "
                      f"{result.final_depth:.1f} m")
        ax.plot(0.0, result.final_depth, "s", ms=4, color=colour, clip_on=False)
    edge = params.anchor_fin_offset
    ax.axhspan(*GJOA_PENETRATIONS, color="0.9", zorder=0,
               label="Gjoa DPAs' reported tip penetrations")
    ax.axhline(0.0, color="0.35", lw=0.9, ls="--")
    ax.axhline(edge, color="0.6", lw=0.8, ls=":")
    ax.annotate("fins' leading edge at the mudline", xy=(1.0, edge),
                xycoords=("axes fraction", "data"), xytext=(-4, 3),
                textcoords="offset points", ha="right", va="bottom", fontsize=7.5,
                color="0.4")
    ax.set_xlabel("downward speed u (m/s)")
    ax.set_ylabel("tip depth below the mudline d (m); negative above it")
    ax.set_title("(a) speed against depth", loc="left")
    ax.set_xlim(left=0.0)
    ax.set_ylim(max(finned.final_depth, finless.final_depth) * 1.05, -5.0)
    ax.legend(fontsize=8, loc="center left")


def _draw_share(ax, params, finned) -> None:
    depth, share = fin_share(params, finned)
    ax.plot(100.0 * share, depth, color="tab:blue", lw=1.8)
    ax.set_xlabel("fins' share of the soil resistance (%)")
    ax.set_ylabel("tip depth below the mudline d (m)")
    ax.set_title("(b) the fins' share along the path", loc="left")
    ax.set_xlim(0.0, min(100.0, 10.0 * np.ceil(12.0 * float(share.max()))))
    ax.set_ylim(finned.final_depth * 1.05, 0.0)
    ax.axhline(params.anchor_fin_offset, color="0.6", lw=0.8, ls=":")


def write_figure(path: Path, params, drop_height: float) -> tuple:
    """Write the two panels to ``path``; return the finned and finless predictions."""
    finned, finless = predictions(params, drop_height)
    fig = Figure(figsize=(11.0, 5.4), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    ax_speed, ax_share = fig.subplots(1, 2)
    _draw_speed(ax_speed, params, finned, finless)
    _draw_share(ax_share, params, finned)
    p = params
    fig.suptitle(f"Finned DPA (config/scenarios/finned_dpa.yaml): {p.anchor_mass / 1e3:g} t, "
                 f"length {p.anchor_length:g} m, R = {p.anchor_radius:g} m, "
                 f"{p.anchor_fin_count} fins {p.anchor_fin_length:g} m x "
                 f"{p.anchor_fin_span:g} m; released at rest {drop_height:g} m above the "
                 "mudline", fontsize=9)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return finned, finless


def main(argv=None) -> int:
    """Write the figure and print the two final depths."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument("--params-file", type=Path, default=SCENARIO)
    parser.add_argument("--drop-height", type=float, default=75.0, metavar="H")
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args(argv)
    params = load_parameters(args.params_file)
    finned, finless = write_figure(args.out, params, args.drop_height)
    depth, share = fin_share(params, finned)
    print(f"wrote {args.out}: with fins impact {finned.impact_speed:.2f} m/s, rest "
          f"{finned.final_depth:.2f} m (top {finned.final_depth - params.anchor_length:.2f}"
          f" m); without fins impact {finless.impact_speed:.2f} m/s, rest "
          f"{finless.final_depth:.2f} m; fins' share at rest {100 * share[-1]:.1f} %, "
          f"largest {100 * share.max():.1f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
