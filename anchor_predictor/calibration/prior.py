# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The site investigation as the calibration's prior (docs/calibration.md, "Method").

A fitted parameter that the site file lists in ``uncertainty.parameters`` is lognormal a
priori, as the band reads it (docs/uncertainty.md): median the site value, log-space SD
sqrt(ln(1 + cov^2)), correlation ``uncertainty.correlation``. Its whitened residuals
join the fit's least squares, so the optimum is the posterior's mode in log space.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.linalg import solve_triangular

from anchor_predictor.physics.schema.parameters import Parameters


@dataclass(frozen=True)
class Prior:
    """
    The site file's lognormal prior on the fitted parameters it lists (log space).

    ``names`` in fit order; ``median`` the site values; ``sd`` the log-space standard
    deviations; ``correlation`` theirs (from ``uncertainty.correlation``, identity if
    none).
    """

    names: tuple
    median: np.ndarray
    sd: np.ndarray
    correlation: np.ndarray

    @classmethod
    def of_site(cls, base: Parameters, fitted: Sequence[str]) -> "Prior":
        listed = list(base.uncertainty_parameters)
        names = tuple(n for n in fitted if n in listed)
        idx = [listed.index(n) for n in names]
        cov = np.array([base.uncertainty_cov[i] for i in idx], float)
        full = (np.reshape(base.uncertainty_correlation, (len(listed), len(listed)))
                if base.uncertainty_correlation else np.eye(len(listed)))
        return cls(names, np.array([float(base[n]) for n in names]),
                   np.sqrt(np.log1p(cov ** 2)), np.asarray(full)[np.ix_(idx, idx)])

    def sub(self, names: Sequence[str]) -> "Prior":
        """Return the prior of those of ``names`` it covers (fit order of ``names``)."""
        keep = [n for n in names if n in self.names]
        idx = [self.names.index(n) for n in keep]
        return Prior(tuple(keep), self.median[idx], self.sd[idx],
                     self.correlation[np.ix_(idx, idx)])

    def residuals(self, values: dict) -> np.ndarray:
        """L^-1 ln(theta / theta_0) / sd: unit normals a priori (an empty prior: none)."""
        if not self.names:
            return np.empty(0)
        u = np.log(np.array([values[n] for n in self.names]) / self.median) / self.sd
        return solve_triangular(np.linalg.cholesky(self.correlation), u, lower=True)
