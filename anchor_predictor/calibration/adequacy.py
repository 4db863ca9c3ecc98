# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Is the fitted model adequate for the drops? Said out loud (docs/calibration.md).

A fit warns when any of these holds:

* the data's reduced chi-square is beyond its 99th percentile for the degrees of freedom
  (``scipy.stats.chi2``): the residuals are larger than the stated errors allow;
* a fitted value with a site prior ends more than PRIOR_SDS prior standard deviations
  (log space) from the site value: the drops and the site investigation disagree;
* a fitted value leaves its physically plausible range (PLAUSIBLE): a misspecified model
  often buys its fit with an absurd adhesion or rate parameter.

And how far each prior moved: per parameter with a site prior, the shift of the
posterior's median in prior standard deviations and the ratio of the posterior's
log-space SD to the prior's.
"""

from __future__ import annotations

import math

from .fit import FitResult

PRIOR_SDS = 3.0
PLAUSIBLE = {"soil.adhesion_factor": (0.1, 1.0), "soil.rate_parameter": (0.05, 1.5)}
QUANTILE = 0.99


def prior_report(result: FitResult) -> dict:
    """
    Return {name: prior and how the drops moved it, or None for a flat prior}.

    Each entry: the prior's median and CoV, ``shift_prior_sd`` (ln(posterior median /
    prior median) over the prior's log SD) and ``sd_ratio`` (posterior log SD over the
    prior's: 1 = the drops taught nothing, 0.1 = ten times narrower).
    """
    out: dict = {n: None for n in result.names}
    prior = result.prior
    if prior is None:
        return out
    for i, name in enumerate(prior.names):
        sd = float(prior.sd[i])
        entry: dict[str, float | None] = {"median": float(prior.median[i]),
                                          "cov": math.sqrt(math.expm1(sd * sd))}
        value, se = result.estimate[name], result.standard_error[name]
        if result.identifiable[name] and se is not None and value > 0:
            entry["shift_prior_sd"] = math.log(value / prior.median[i]) / sd
            entry["sd_ratio"] = (se / value) / sd
        else:
            entry["shift_prior_sd"] = entry["sd_ratio"] = None
        out[name] = entry
    return out


def model_adequacy(result: FitResult) -> dict:
    """Return {"reduced_chi2", "chi2_99_reduced", "warning": None or one line}."""
    from scipy.stats import chi2

    reduced = result.chi2 / result.dof
    limit = float(chi2.ppf(QUANTILE, result.dof)) / result.dof
    reasons = []
    if reduced > limit:
        reasons.append(f"reduced chi-square {reduced:.2f} > {limit:.2f} (its "
                       f"{100 * QUANTILE:.0f}th percentile for {result.dof} degrees of "
                       "freedom)")
    for name, entry in prior_report(result).items():
        shift = entry and entry["shift_prior_sd"]
        if shift is not None and abs(shift) > PRIOR_SDS:
            reasons.append(f"{name} = {result.estimate[name]:.4g} is {abs(shift):.1f} prior "
                           f"SDs from the site value {entry['median']:g}")
    for name, (low, high) in PLAUSIBLE.items():
        if name in result.names and result.identifiable[name] and \
                not low <= result.estimate[name] <= high:
            reasons.append(f"{name} = {result.estimate[name]:.4g} outside the physically "
                           f"plausible {low:g}-{high:g}")
    warning = None
    if reasons:
        warning = ("the model may be wrong for these drops (its uncertainty is then "
                   "understated): " + "; ".join(reasons))
    return {"reduced_chi2": reduced, "chi2_99_reduced": limit, "warning": warning}
