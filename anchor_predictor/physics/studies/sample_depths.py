# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The band's samples' final depths from one run, maybe left unfinished (units: m, s, m/s).

What ``band.band_or_depths`` returns where a watch stopped its run, and
``sample_bounds.run_samples`` for a plan's run of a few samples: per sample, with the
model error, the moving ones' depths and the failed ones' (``quantile`` reads them).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SampleDepths:
    """
    The band's final depths per sample (m, with the model error), maybe left unfinished.

    ``final_depth`` is NaN where a sample failed (``failed``) or was still moving when a
    watch stopped the run; those (``moving``) end at least ``moving_depth`` deep (their
    depth then, with the model error) or do not come to rest.
    """

    final_depth: np.ndarray
    failed: np.ndarray
    moving: np.ndarray          # sample indices
    moving_depth: np.ndarray    # m
    time_to_rest: np.ndarray    # s from the start state, NaN where not at rest
    failure_depth: np.ndarray   # m, with the model error, where a failed one was failed
    impact_speed: np.ndarray | None   # m/s; None for a start in the soil


def sample_depths_of(soil, final: np.ndarray, t_rest: np.ndarray, impact: np.ndarray | None,
                     factor: np.ndarray, error: np.ndarray, n: int) -> SampleDepths:
    """
    Return the first ``n`` rows of a soil run (``vector.SoilRun``) as :class:`SampleDepths`.

    ``final``, ``t_rest``, ``impact`` are the run's rows (m, s, m/s); ``factor`` and
    ``error`` the samples' model error (a depth d is given as d factor + error).
    """
    moving, depth = soil.moving if soil.moving is not None else (np.zeros(0, int),
                                                                 np.zeros(0))
    rows = moving < n
    return SampleDepths(final[:n] * factor + error, soil.failed[:n].copy(), moving[rows],
                        depth[rows] * factor[moving[rows]] + error[moving[rows]],
                        t_rest[:n].copy(), soil.failure_depth[:n] * factor + error,
                        None if impact is None else impact[:n])
