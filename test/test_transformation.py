from types import SimpleNamespace

import pytest

from lab4.transformation import camera2Robot, main, transform_tags_to_robot_frame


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


def test_main_prints_every_detection(lab4_bag, capsys):
    assert main([lab4_bag]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == 'stamp,id,x,y,z'
    assert len(out) - 1 == 913   # 420*1 + 93*2 + 81*3 + 16*4 detections in lab4.bag
    stamp, tag_id, x, y, z = out[1].split(',')
    assert int(tag_id) == 30 and float(x) == pytest.approx(2.6073, abs=1e-4)


def test_main_missing_bag_is_one_line_error(tmp_path, capsys):
    assert main([str(tmp_path / 'missing.bag')]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith('error: bag not found')
