# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The reference's vectorised quadrature (physics/integrate/quadrature.py).

``gauss_kronrod`` held to the rule's exactness, to each integral's own relative
tolerance, and stopped by rounding noise with a warning.
"""

import math

import numpy as np
import pytest

from anchor_predictor.physics.integrate import quadrature as rule
from anchor_predictor.physics.integrate.quadrature import QuadratureShortfall, gauss_kronrod


def test_the_kronrod_rule_is_exact_to_degree_31_around_gauss_legendre_10():
    nodes, weights = rule.KRONROD_NODES, rule.KRONROD_WEIGHTS
    x10, w10 = np.polynomial.legendre.leggauss(10)
    assert nodes[1::2] == pytest.approx(x10, abs=1e-15)
    assert rule.GAUSS_WEIGHTS[1::2] == pytest.approx(w10, rel=1e-14)
    assert not rule.GAUSS_WEIGHTS[::2].any()
    n = np.arange(32)
    exact = np.where(n % 2 == 0, 2.0 / (n + 1), 0.0)
    assert weights @ nodes[:, None] ** n == pytest.approx(exact, abs=1e-15)
    assert rule.GAUSS_WEIGHTS @ nodes[:, None] ** n[:20] == pytest.approx(
        exact[:20], abs=1e-15)


def test_the_quadrature_holds_each_integral_to_its_own_relative_tolerance():
    """A norm-wise test would stop on the large smooth integral, long before the small one."""
    got = gauss_kronrod(lambda x: np.stack((1e8 * np.cos(x), 1e-8 * np.sqrt(x)), axis=-1),
                        [0.0, 1.0])
    assert got[0] == pytest.approx(1e8 * math.sin(1.0), rel=1e-12)
    assert got[1] == pytest.approx(1e-8 * 2.0 / 3.0, rel=1e-10, abs=0.0)


def test_rounding_noise_stops_the_quadrature_with_a_shortfall_warning():
    rng = np.random.default_rng(1)
    with pytest.warns(QuadratureShortfall, match="roundoff") as caught:
        got = gauss_kronrod(lambda x: (1.0 + 1e-7 * rng.standard_normal(x.size))[:, None],
                            [0.0, 1.0])
    assert got[0] == pytest.approx(1.0, rel=1e-6)
    assert caught[0].message.relative_error > 1e-10
