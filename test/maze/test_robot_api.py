import math

import numpy as np
import pytest

from lab4.maze.robot_api import lidar_median_range, lidar_ray_angles, lidar_rays_toward
from lab4.maze.robots import ROSBOT


def test_ray_angles_follow_fairis_order():
    angles = lidar_ray_angles(ROSBOT.lidar_rays)
    assert angles.shape == (ROSBOT.lidar_rays,)
    assert angles[0] == pytest.approx(3.14)
    assert angles[-1] == pytest.approx(-3.14)
    for index, bearing in ((200, math.pi / 2), (400, 0.0), (600, -math.pi / 2)):   # left, forward, right
        assert angles[index] == pytest.approx(bearing, abs=0.01)


def test_rays_toward_a_bearing_wrap_around_backwards():
    ahead = lidar_rays_toward(0.0, math.radians(4.0), ROSBOT.lidar_rays)
    assert 400 in ahead and ahead.size == 18
    behind = lidar_rays_toward(math.pi, math.radians(4.0), ROSBOT.lidar_rays)
    assert 0 in behind and ROSBOT.lidar_rays - 1 in behind     # both ends of the image point backwards
    assert lidar_rays_toward(3 * math.pi, math.radians(4.0), ROSBOT.lidar_rays).tolist() == behind.tolist()


def test_median_range_skips_rays_without_a_hit():
    ranges = np.full(ROSBOT.lidar_rays, np.inf)
    ranges[lidar_rays_toward(math.pi / 2, math.radians(2.0), ROSBOT.lidar_rays)] = 0.49
    ranges[200] = np.inf
    assert lidar_median_range(ranges, math.pi / 2, math.radians(2.0)) == pytest.approx(0.49)
    assert lidar_median_range(ranges, 0.0, math.radians(2.0)) == math.inf


def test_ray_angles_are_computed_once_and_read_only():
    angles = lidar_ray_angles(ROSBOT.lidar_rays)
    assert lidar_ray_angles(ROSBOT.lidar_rays) is angles
    with pytest.raises(ValueError):
        angles[0] = 0.0
