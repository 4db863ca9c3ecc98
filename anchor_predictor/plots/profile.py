# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The site-profile panel of ``anchor-predict --plot`` (docs/model.md C11).

Undrained shear strength s_u (with ``soil.strength_scale``) against depth on a downward
axis, the profile's points marked, its extrapolation below the last point dashed, and
each case's final tip depth as a line in that case's colour; with a density profile,
the density on a second (top) axis.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from anchor_predictor.physics.prediction.predictor import Prediction
from anchor_predictor.physics.schema.parameters import Parameters
from anchor_predictor.physics.soil.profile import SoilProfile


def draw_strength_profile(ax, params: Parameters, results: Sequence[Prediction],
                          colours, title: str) -> None:
    """Draw the panel on ``ax`` (a matplotlib Axes)."""
    prof = SoilProfile.from_parameters(params)
    finals = [r.final_depth for r in results]
    bottom = 1.1 * max(prof.last_depth, *finals, 1.0)
    inside = np.linspace(0.0, prof.last_depth, 400)
    below = np.linspace(prof.last_depth, bottom, 50)
    ax.plot(prof.strength_at(inside) / 1e3, inside, color="0.15", lw=1.8,
            label="design profile")
    ax.plot(prof.strength_at(below) / 1e3, below, color="0.15", lw=1.4, ls="--",
            label="extrapolated")
    ax.plot(prof.strength / 1e3, prof.depth, "o", ms=3.5, color="0.15")
    ax.axhspan(prof.last_depth, bottom, color="#f6e7e7", zorder=0)
    for depth, colour, result in zip(finals, colours, results):
        ax.axhline(depth, color=colour, lw=1.3)
        ax.annotate(f"{depth:.1f} m" + (" (beyond profile)" if result.beyond_profile
                                        else ""),
                    xy=(1.0, depth), xycoords=("axes fraction", "data"), xytext=(-4, 2),
                    textcoords="offset points", ha="right", va="bottom", fontsize=7.5,
                    color="0.2")
    ax.plot([], [], "-", color="0.4", lw=1.3, label="final tip depth")
    scale = params.soil_strength_scale
    ax.set_xlabel("undrained shear strength s$_u$ (kPa)"
                  + (f", x {scale:g} (strength_scale)" if scale != 1.0 else ""))
    ax.set_ylabel("depth below the mudline (m)")
    ax.set_title(title, loc="left")
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom, 0.0)
    if params.soil_profile_density:
        top = ax.twiny()
        top.plot(prof.density_at(np.concatenate([inside, below])),
                 np.concatenate([inside, below]), color="tab:brown", lw=1.0, ls=":")
        top.set_xlabel("bulk density (kg/m$^3$), dotted", color="tab:brown", fontsize=8)
        top.tick_params(axis="x", colors="tab:brown", labelsize=7.5)
        top.set_ylim(bottom, 0.0)
    ax.grid(True, color="0.85", lw=0.7)
    ax.set_axisbelow(True)
    ax.legend(fontsize=8, loc="lower left", framealpha=0.9)
