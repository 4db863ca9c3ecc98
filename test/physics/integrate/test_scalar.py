# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The scalar integrator's step control (physics/integrate/scalar.py).

Every trial step is observed (``_try_step`` wrapped), so the rule is held directly: the
step after one that needed a rejection may not grow (Hairer, Norsett & Wanner II.4),
and one taken without a rejection grows by the error's factor.
"""

import pytest

from anchor_predictor.physics.integrate import dopri
from anchor_predictor.physics.integrate import scalar as motion


def _trials(monkeypatch, acceleration, d0, u0, first_step):
    """Integrate to rest; return every trial step as (d, h, error norm), in order."""
    trials = []
    try_step = motion._try_step

    def spy(a_fun, d, u, a, h, *rest):
        out = try_step(a_fun, d, u, a, h, *rest)
        trials.append((d, h, out[3]))
        return out

    monkeypatch.setattr(motion, "_try_step", spy)
    motion.integrate(acceleration, d0, u0, [motion.Crossing(1, 0.0, -1)], t_max=10.0,
                     first_step=first_step)
    return trials


def test_the_step_after_a_rejected_one_does_not_grow(monkeypatch):
    """
    Check the step size that follows an accepted step, with and without a rejection.

    Free flight (no acceleration: every step exact, error 0) onto a braking layer at
    d = 1 m: a step across the jump is rejected, the shorter one then accepted with
    error 0 would grow tenfold; after the rejection it may not.
    """
    def braking_layer(d, u):
        return 0.0 if d < 1.0 else -2.0

    trials = _trials(monkeypatch, braking_layer, 0.0, 1.0, first_step=1.2)
    assert trials[0][2] >= 1.0, "the first step (across the layer) should be rejected"
    after_rejection = after_clean = 0
    for i in range(1, len(trials) - 1):
        (_, _, err_prev), (d, h, err), (d_next, h_next, _) = trials[i - 1:i + 2]
        if err >= 1.0:
            continue
        assert d_next > d  # the next trial starts where this accepted step ended
        if err_prev >= 1.0:
            after_rejection += 1
            assert h_next <= h, (i, d, h, h_next)
        else:
            after_clean += 1
            factor = dopri.MAX_FACTOR if err == 0.0 else min(
                dopri.MAX_FACTOR, dopri.SAFETY * err ** dopri.ERR_EXP)
            assert h_next == pytest.approx(h * factor, rel=1e-12), (i, d, h, h_next)
    assert after_rejection >= 3 and after_clean >= 1
