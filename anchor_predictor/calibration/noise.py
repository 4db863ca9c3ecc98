"""The measurement-error model of the calibration: which errors a recorded drop carries,
how large (1 sigma, options with stated defaults), and how they are correlated.

Per drop, the speed residuals along the path (water phase, impact, soil) share
errors, so they are whitened together with the Cholesky factor of their covariance

    Sigma = diag(speed^2 + (height s_i)^2 [water] or (depth_walk s_i)^2 [soil])
            + bias^2 11^T + dead_reckoning^2 s~ s~^T

where s_i = du/dd of the prediction at the point (a / u, 1/s), s~ is s on the impact
and soil points and 0 on the water points:

* ``speed`` (m/s): white noise of each IMU velocity sample;
* ``bias`` (m/s): the IMU's velocity error common to a whole drop (the integrated
  accelerometer bias, a random walk that changes little over the few seconds of a fall);
* ``height`` (m): white noise of each altimeter reading, which moves the compared
  water-phase point along the path (errors-in-variables: effective variance);
* ``dead_reckoning`` (m): error of the dead-reckoned depth common to the soil points
  (the last altimeter reading it starts from, the bias integrated over the penetration,
  the trapezoids across the impact), again through the slope;
* ``depth_walk`` (m): the part of the dead-reckoned depth error that differs from point
  to point (the white noise integrated), so the steep end of the path near rest, where
  a centimetre of depth is a large change of speed, counts for little;
* ``depth`` (m): the surveyed final embedment, independent of the rest.

The defaults are those of the project's drop simulator (``sim.drop``: altimeter 0.05 m,
IMU 0.03 m/s white plus 0.01 m/s/sqrt(s) drift, i.e. about 0.03 m/s after 10 s) and a
survey of the tip embedment good to 0.2 m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from scipy.linalg import cho_factor, cho_solve, solve_triangular

DEFAULTS = {"speed": 0.03, "bias": 0.03, "height": 0.05, "dead_reckoning": 0.1,
            "depth_walk": 0.02, "depth": 0.2}
UNITS = {"speed": "m/s", "bias": "m/s", "height": "m", "dead_reckoning": "m",
         "depth_walk": "m", "depth": "m"}
# Slopes are capped (1/s): at rest the speed-depth curve is vertical.
MAX_SLOPE = 200.0


class NoiseError(ValueError):
    """A noise setting out of range (one-line message)."""


@dataclass(frozen=True)
class Noise:
    """1-sigma measurement errors (see the module doc; SI units)."""

    speed: float = DEFAULTS["speed"]
    bias: float = DEFAULTS["bias"]
    height: float = DEFAULTS["height"]
    dead_reckoning: float = DEFAULTS["dead_reckoning"]
    depth_walk: float = DEFAULTS["depth_walk"]
    depth: float = DEFAULTS["depth"]

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            positive = f.name in ("speed", "depth")
            if (isinstance(value, bool) or not isinstance(value, (int, float))
                    or not math.isfinite(value) or value < 0 or (positive and value == 0)):
                raise NoiseError(f"{f.name} noise = {value!r}: must be a finite number "
                                 f"{'> 0' if positive else '>= 0'} ({UNITS[f.name]})")


def path_covariance(noise: Noise, water_slopes: np.ndarray, soil_slopes: np.ndarray
                    ) -> np.ndarray:
    """Sigma of one drop's speed residuals, water points first, then impact/soil points
    (slopes du/dd in 1/s at the points)."""
    sw = np.clip(np.abs(water_slopes), 0.0, MAX_SLOPE)
    ss = np.clip(np.abs(soil_slopes), 0.0, MAX_SLOPE)
    diag = np.concatenate([noise.speed ** 2 + (noise.height * sw) ** 2,
                           noise.speed ** 2 + (noise.depth_walk * ss) ** 2])
    shared = np.concatenate([np.zeros_like(sw), ss])
    n = diag.size
    return (np.diag(diag) + noise.bias ** 2 * np.ones((n, n))
            + noise.dead_reckoning ** 2 * np.outer(shared, shared))


class Whitener:
    """Whitening of one drop's speed residuals: w = L^-1 r with Sigma = L L^T, Sigma
    fixed when built (from the slopes of a reference prediction)."""

    def __init__(self, noise: Noise, water_slopes: np.ndarray, soil_slopes: np.ndarray):
        sigma = path_covariance(noise, water_slopes, soil_slopes)
        self.size = sigma.shape[0]
        self.lower = np.linalg.cholesky(sigma) if self.size else np.zeros((0, 0))
        self._cho = cho_factor(sigma, lower=True) if self.size else None

    def __call__(self, residuals: np.ndarray) -> np.ndarray:
        if residuals.size != self.size:
            raise ValueError(f"{residuals.size} residuals for a whitener of {self.size}")
        if not self.size:
            return residuals
        return solve_triangular(self.lower, residuals, lower=True)

    def solve(self, residuals: np.ndarray) -> np.ndarray:
        """Sigma^-1 r (for tests and diagnostics)."""
        return cho_solve(self._cho, residuals)
