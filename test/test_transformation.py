import os
import subprocess
import sys
from types import SimpleNamespace

import pytest

from lab4.transformation import camera2Robot, main, transform_tags_to_robot_frame

SRC = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'src')
SYNTHETIC_BAG = os.path.join(os.path.dirname(SRC), 'data', 'synthetic.bag')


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


def test_main_needs_no_odometry(tmp_path, capsys):
    from test_bag_reader import _tags_only
    tags_only = str(tmp_path / 'tags_only.bag')
    _tags_only(SYNTHETIC_BAG, tags_only)
    assert main([tags_only]) == 0
    captured = capsys.readouterr()
    assert main([SYNTHETIC_BAG]) == 0
    assert captured.out == capsys.readouterr().out    # the same detections, with or without /odom
    assert len(captured.out.splitlines()) > 100


def test_main_without_detections_is_one_line_error(tmp_path, capsys):
    assert main([SYNTHETIC_BAG, '--tag-topic', '/tags']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith('error: ') and 'has no topic /tags' in err[0]


@pytest.mark.parametrize('command', [['-m', 'lab4.transformation'],
                                     [os.path.join(SRC, 'lab4', 'transformation.py')]])
def test_module_and_file_run_main(command):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([SRC, os.environ.get('PYTHONPATH', '')]))
    done = subprocess.run([sys.executable] + command + [SYNTHETIC_BAG], env=env,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == 'stamp,id,x,y,z' and len(lines) > 100
    missing = subprocess.run([sys.executable] + command + ['/nonexistent.bag'], env=env,
                             capture_output=True, text=True, timeout=60)
    assert missing.returncode == 2 and missing.stderr.startswith('error: bag not found')
