# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The clay's rate law: R_f of Sharma (2019) equation (2.11), with docs/model.md C7 and C13.

The strength of rate-dependent clay rises with the strain rate u / (2R) above a
reference rate; every soil model multiplies its strength terms by this R_f (the fast
paths evaluate the same law on plain floats). Units: m, s, 1/s.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from anchor_predictor.physics.arrays import FloatArray


def strain_rate(speed_m_s: ArrayLike, radius_m: float) -> FloatArray:
    """Nominal strain rate u / (2R) (1/s) used in the rate law (section 2.2)."""
    return np.asarray(speed_m_s, float) / (2.0 * radius_m)


def rate_factor(speed_m_s: ArrayLike, radius_m: float, rate_parameter: float,
                reference_strain_rate_1_s: float, law: str = "ln") -> FloatArray:
    """
    R_f = 1 + lambda max(ln(gamma_dot / gamma_dot_ref), 0), equation (2.11).

    Natural logarithm (``law`` 'ln', the paper's) or, with ``law`` 'log10', the
    logarithm to base 10 (lambda per decade, docs/model.md C13); rate effects only above
    the reference rate (docs/model.md C7). A speed of zero or below gives R_f = 1 (the
    solver's scalar path agrees).
    """
    rate = np.maximum(strain_rate(speed_m_s, radius_m), 0.0) / reference_strain_rate_1_s
    log = LOGARITHMS[law]
    with np.errstate(divide="ignore"):
        log_rate = log(np.where(rate > 0.0, rate, 1.0))
    return 1.0 + rate_parameter * np.maximum(log_rate, 0.0)


# The logarithm of each soil.rate_law (docs/model.md C13).
LOGARITHMS = {"ln": np.log, "log10": np.log10}
