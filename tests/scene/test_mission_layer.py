"""Mission playback geometry: poses along the flown track, colours by power."""

import math

import numpy as np
import pytest

from app.scene.mission_layer import Track, euler_zyx_to_wxyz, field_outline, power_colours, segments


def rotation(wxyz):
    w, x, y, z = wxyz
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


@pytest.mark.parametrize("roll, pitch, yaw", [(0.1, -0.2, 0.3), (0.0, 0.0, 1.5), (-0.4, 0.3, -2.0)])
def test_quaternion_is_the_rotation_of_eq2(roll, pitch, yaw):
    c, s = math.cos, math.sin
    r_b = np.array([  # eq. 2
        [c(yaw) * c(pitch), c(yaw) * s(pitch) * s(roll) - s(yaw) * c(roll), c(yaw) * s(pitch) * c(roll) + s(yaw) * s(roll)],
        [s(yaw) * c(pitch), s(yaw) * s(pitch) * s(roll) + c(yaw) * c(roll), s(yaw) * s(pitch) * c(roll) - c(yaw) * s(roll)],
        [-s(pitch), c(pitch) * s(roll), c(pitch) * c(roll)]])
    np.testing.assert_allclose(rotation(euler_zyx_to_wxyz(roll, pitch, yaw)), r_b, atol=1e-12)


def test_pose_interpolates_the_track():
    t = np.array([0.0, 1.0, 2.0])
    track = Track(time_s=t, position_m=np.array([[0, 0, 0], [2, 0, 1], [2, 4, 1.0]]),
                  attitude_rad=np.zeros((3, 3)), power_w=np.array([100.0, 200.0, 150.0]),
                  reference_m=np.zeros((3, 3)))
    position, wxyz = track.pose(1.5)
    np.testing.assert_allclose(position, [2, 2, 1])
    np.testing.assert_allclose(wxyz, [1, 0, 0, 0])
    np.testing.assert_allclose(track.pose(99)[0], [2, 4, 1])  # clamped to the end
    colours = power_colours(track.power_w)
    assert colours[0, 2] == 255 and colours[1, 0] == 255  # lowest blue, highest red
    assert segments(track.position_m).shape == (2, 2, 3)


def test_field_outline_bounds_the_planned_path():
    reference = np.array([[5, 5, 3], [80, 5, 3], [80, 85, 3], [5, 85, 3.0]])
    outline = field_outline(reference)
    assert outline.shape == (4, 2, 3)
    np.testing.assert_allclose(outline[:, 0, :2].min(axis=0), [5, 5])
    np.testing.assert_allclose(outline[:, 0, :2].max(axis=0), [80, 85])
    assert np.all(outline[:, :, 2] == 0)
