"""A flown mission in the scene: field, planned path, trajectory coloured by power, and
the aircraft posed along it. Earth frame ENU, metres (the mission's own frame)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

MAX_SEGMENTS = 3000


@dataclass(frozen=True)
class Track:
    """What playback needs from a MissionResult, downsampled: time (K,), position (K, 3),
    attitude roll/pitch/yaw (K, 3) rad, power (K,) W, reference (K, 3)."""

    time_s: np.ndarray
    position_m: np.ndarray
    attitude_rad: np.ndarray
    power_w: np.ndarray
    reference_m: np.ndarray

    @classmethod
    def from_result(cls, result) -> "Track":
        r = result.downsample(MAX_SEGMENTS + 1)
        return cls(time_s=r.time_s, position_m=r.state[:, 0:3], attitude_rad=r.state[:, 3:6],
                   power_w=r.power_w, reference_m=r.reference_m)

    @classmethod
    def from_series(cls, series: dict) -> "Track":
        """From the JSON time series a mission job stores (MissionResult.series())."""
        column = lambda *names: np.column_stack([np.asarray(series[n], dtype=float) for n in names])  # noqa: E731
        return cls(time_s=np.asarray(series["time_s"], dtype=float),
                   position_m=column("x_m", "y_m", "z_m"),
                   attitude_rad=column("roll_rad", "pitch_rad", "yaw_rad"),
                   power_w=np.asarray(series["power_w"], dtype=float),
                   reference_m=np.asarray(series["reference_m"], dtype=float))

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1] - self.time_s[0])

    def pose(self, time_s: float) -> tuple[np.ndarray, np.ndarray]:
        """Position (3,) and orientation quaternion wxyz (4,) at ``time_s`` (interpolated)."""
        t = np.clip(time_s, self.time_s[0], self.time_s[-1])
        position = np.array([np.interp(t, self.time_s, self.position_m[:, k]) for k in range(3)])
        roll, pitch, yaw = (float(np.interp(t, self.time_s, self.attitude_rad[:, k])) for k in range(3))
        return position, euler_zyx_to_wxyz(roll, pitch, yaw)


def euler_zyx_to_wxyz(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Quaternion of R_B = R_z(yaw) R_y(pitch) R_x(roll) (eq. 2), scalar first."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return np.array([cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                     cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy])


def power_colours(power_w: np.ndarray) -> np.ndarray:
    """Blue (lowest power) to red (highest) per sample, (K, 3) uint8."""
    low, high = float(np.nanmin(power_w)), float(np.nanmax(power_w))
    share = np.clip((power_w - low) / max(high - low, 1e-9), 0.0, 1.0)
    return (np.stack([share, 0.2 * np.ones_like(share), 1.0 - share], axis=1) * 255).astype(np.uint8)


def segments(points: np.ndarray) -> np.ndarray:
    """Consecutive points as (K-1, 2, 3) line segments."""
    return np.stack([points[:-1], points[1:]], axis=1)


def field_outline(reference_m: np.ndarray) -> np.ndarray:
    """The rectangle the planned path covers, on the ground, as (4, 2, 3) segments."""
    (x0, y0), (x1, y1) = reference_m[:, :2].min(axis=0), reference_m[:, :2].max(axis=0)
    corners = np.array([[x0, y0, 0.0], [x1, y0, 0.0], [x1, y1, 0.0], [x0, y1, 0.0]])
    return np.stack([corners, np.roll(corners, -1, axis=0)], axis=1)


def draw(scene, track: Track) -> list:
    """Field, planned path and the flown trajectory coloured by power; returns the handles."""
    colours = power_colours(track.power_w)
    flown = segments(track.position_m)
    return [
        scene.add_line_segments("/mission/field", field_outline(track.reference_m), (90, 160, 60),
                                thickness=0.15),
        scene.add_line_segments("/mission/planned", segments(track.reference_m), (150, 150, 150),
                                thickness=0.05),
        scene.add_line_segments("/mission/flown", flown, np.stack([colours[:-1], colours[1:]], axis=1),
                                thickness=0.12),
    ]
