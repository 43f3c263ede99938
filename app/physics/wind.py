"""Wind in the earth frame for the disturbance d of eq. 9: steady, gusts, turbulence.

The simulator reads the wind from a table sampled at ``WIND_TABLE_RATE_HZ`` and interpolates
linearly between samples (flight.py); drag acts on the air velocity relative to the body.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.signal import lfilter

from app.physics import validation as check

WIND_TABLE_RATE_HZ = 20.0


@dataclass(frozen=True)
class Gust:
    """A discrete 1-cosine gust (MIL-F-8785C shape), earth frame ENU: the wind rises from
    zero to ``peak_m_s`` and back over ``duration_s`` from ``start_s``."""

    start_s: float
    duration_s: float
    peak_m_s: tuple[float, float, float]

    def __post_init__(self) -> None:
        check.non_negative(self.start_s, "gust.start_s")
        check.positive(self.duration_s, "gust.duration_s")
        check.vector3(self.peak_m_s, "gust.peak_m_s")


@dataclass(frozen=True)
class Wind:
    """Wind in the earth frame (ENU, m/s, the velocity of the air): steady, plus discrete
    gusts, plus turbulence as a first-order Gauss-Markov process per axis with standard
    deviation ``turbulence_m_s`` and correlation time ``turbulence_time_constant_s``."""

    steady_m_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gusts: tuple[Gust, ...] = ()
    turbulence_m_s: float = 0.0
    turbulence_time_constant_s: float = 2.0
    seed: int = 0

    def __post_init__(self) -> None:
        check.vector3(self.steady_m_s, "wind.steady_m_s")
        check.in_range(self.turbulence_m_s, "wind.turbulence_m_s", 0.0, 20.0, "m/s")
        check.positive(self.turbulence_time_constant_s, "wind.turbulence_time_constant_s")

    def table(self, duration_s: float, rate_hz: float = WIND_TABLE_RATE_HZ) -> np.ndarray:
        """(K, 3) wind samples at ``rate_hz`` from t = 0 to ``duration_s``."""
        count = int(math.ceil(duration_s * rate_hz)) + 2
        t = np.arange(count) / rate_hz
        wind = np.tile(np.asarray(self.steady_m_s, dtype=float), (count, 1))
        for gust in self.gusts:
            phase = (t - gust.start_s) / gust.duration_s
            inside = (phase >= 0.0) & (phase <= 1.0)
            shape = np.where(inside, 0.5 * (1.0 - np.cos(2.0 * math.pi * phase)), 0.0)
            wind += shape[:, None] * np.asarray(gust.peak_m_s, dtype=float)
        if self.turbulence_m_s > 0:
            a = math.exp(-1.0 / (rate_hz * self.turbulence_time_constant_s))
            noise = np.random.default_rng(self.seed).standard_normal((count, 3))
            noise[0] /= math.sqrt(1.0 - a * a)  # start in the stationary distribution
            gain = self.turbulence_m_s * math.sqrt(1.0 - a * a)
            wind += lfilter([gain], [1.0, -a], noise, axis=0)
        return wind
