import math

import numpy as np
import pytest

from lab4.maze.robot_api import lidar_ray_angles, lidar_rays_toward
from lab4.maze.robots import HAMBOT, ROBOTS, ROSBOT, robot_model


@pytest.mark.parametrize('model, back, left, front, right', [(ROSBOT, 0, 200, 400, 600), (HAMBOT, 0, 90, 180, 270)])
def test_lidar_index_convention(model, back, left, front, right):
    # FAIRIS_FACTS: the range image runs clockwise from the rear
    angles = model.lidar_angles
    assert angles.shape == (model.lidar_rays,)
    for index, bearing in ((back, math.pi), (left, math.pi / 2), (front, 0.0), (right, -math.pi / 2)):
        assert abs(math.remainder(angles[index] - bearing, 2 * math.pi)) < 0.01
    assert np.all(np.diff(angles) < 0)                              # clockwise seen from above
    assert lidar_ray_angles(model.lidar_rays) is angles             # a range image's length names its layout
    assert front in lidar_rays_toward(0.0, math.radians(0.6), model.lidar_rays)


def test_hambot_rays_are_whole_degrees():
    assert np.degrees(HAMBOT.lidar_angles) == pytest.approx(180.0 - np.arange(360))


def test_generations_as_fairis_lite_gives_them():
    assert (ROSBOT.wheel_radius, ROSBOT.axle_length, ROSBOT.max_wheel_velocity, len(ROSBOT.wheel_names)) == \
        (0.043, 0.265, 26.0, 4)
    assert (HAMBOT.wheel_radius, HAMBOT.axle_length, HAMBOT.max_wheel_velocity, len(HAMBOT.wheel_names)) == \
        (0.045, 0.184, 20.0, 2)
    assert (ROSBOT.camera_width, ROSBOT.camera_height, ROSBOT.camera_fov, HAMBOT.camera_fov) == (640, 480, 1.04, 0.785)
    assert ROSBOT.side_mask().tolist() == [True, False, True, False]
    assert len(ROSBOT.range_sensors) == 4 and HAMBOT.range_sensors == ()


def test_robot_model_by_name():
    assert robot_model('hambot') is HAMBOT and sorted(ROBOTS) == ['hambot', 'rosbot']
    with pytest.raises(ValueError, match="unknown robot 'nao' \\(robots: hambot, rosbot\\)"):
        robot_model('nao')
