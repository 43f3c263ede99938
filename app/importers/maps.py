"""EPU maps like the paper's Figures 3-6, as data: measured quantities against throttle,
and efficiency against power, from the stored points of an imported setup.

Throttle is the ESC signal on the standard servo scale, 1000 µs = 0 and 2000 µs = 1.
Points are averaged per 1 % of throttle (a step test holds many samples per step), so
the maps stay small whatever the file's length.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

ESC_MIN_US = 1000.0
ESC_SPAN_US = 1000.0
THROTTLE_BIN = 0.01
MAX_EFFICIENCY_POINTS = 100
SERIES = ("thrust_n", "torque_nm", "omega_rad_s", "voltage_v", "current_a", "power_w")
THROTTLE_BASIS = "ESC signal on the servo scale: 1000 µs = 0, 2000 µs = 1"


def _column(points: Sequence[dict], name: str) -> np.ndarray:
    return np.array([np.nan if p.get(name) is None else float(p[name]) for p in points])


def _means(groups: np.ndarray, values: np.ndarray, count: int) -> list[float | None]:
    keep = np.isfinite(values)
    sums = np.bincount(groups[keep], weights=values[keep], minlength=count)
    counts = np.bincount(groups[keep], minlength=count)
    return [float(s / c) if c else None for s, c in zip(sums, counts, strict=True)]


def epu_maps(points: Sequence[dict] | None) -> dict | None:
    """The maps of stored points (dicts as in EPUSetupRow.measured_points), None without."""
    if not points:
        return None
    esc = _column(points, "esc_us")
    power = _column(points, "power_w")
    thrust = _column(points, "thrust_n")
    result: dict = {"throttle_basis": THROTTLE_BASIS, "throttle": None, "efficiency": None}
    if np.any(np.isfinite(esc)):
        throttle = np.round((esc - ESC_MIN_US) / ESC_SPAN_US / THROTTLE_BIN) * THROTTLE_BIN
        keep = np.isfinite(throttle)
        bins, groups = np.unique(throttle[keep], return_inverse=True)
        result["throttle"] = {
            "throttle": [round(float(b), 4) for b in bins],
            "samples": np.bincount(groups, minlength=bins.size).tolist(),
            **{name: _means(groups, _column(points, name)[keep], bins.size) for name in SERIES},
        }
    usable = np.isfinite(power) & (power > 0) & np.isfinite(thrust)
    if np.any(usable):
        order = np.argsort(power[usable])
        p, t = power[usable][order], thrust[usable][order]
        count = min(p.size, MAX_EFFICIENCY_POINTS)
        groups = np.arange(p.size) * count // p.size  # equal-size groups in power order
        mean_power = np.array(_means(groups, p, count), dtype=float)
        mean_thrust = np.array(_means(groups, t, count), dtype=float)
        result["efficiency"] = {
            "power_w": mean_power.tolist(),
            "efficiency_n_per_w": (mean_thrust / mean_power).tolist(),
        }
    return result
