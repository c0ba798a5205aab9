from types import SimpleNamespace

import pytest

from lab4.localization.transformation import camera2Robot, transform_tags_to_robot_frame

@pytest.mark.parametrize('camera, robot', [
    ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0)),     # straight ahead of the lens is robot +x
    ((1.0, 0.0, 0.0), (0.0, -1.0, 0.0)),    # image right is robot right (-y)
    ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),     # optical y (down) maps to robot z per the lab helper
    ((0.725, 0.049, 2.607), (2.607, -0.725, 0.049)),
])
def test_camera2robot_known_vectors(camera, robot):
    assert camera2Robot(*camera) == pytest.approx(robot)


def test_camera2robot_is_not_the_cpp_typo():
    # The C++ twin of the helper sets robot_y = -camera_z; the right one is -camera_x.
    assert camera2Robot(0.3, 0.0, 2.0)[1] == pytest.approx(-0.3)


def _detection(tag_id, x, y, z):
    position = SimpleNamespace(x=x, y=y, z=z)
    return SimpleNamespace(id=tag_id, pose=SimpleNamespace(pose=SimpleNamespace(position=position)))


def test_transform_tags_to_robot_frame():
    tags = transform_tags_to_robot_frame([_detection(30, 0.5, 0.1, 2.0), _detection(4, -1.0, 0.0, 3.0)])
    assert tags == [(30, 2.0, -0.5, 0.1), (4, 3.0, 1.0, 0.0)]
