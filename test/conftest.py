"""Shared fixtures: the package sources first on sys.path, and the course data by path."""
import os
import sys

import pytest

PKG_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(PKG_DIR, 'src'))


def _data_dir():
    return os.environ.get('LAB4_DATA_DIR') or os.path.join(PKG_DIR, '..', 'shared', 'data')


@pytest.fixture(scope='session')
def course_data():
    """Path to the course data folder (LAB4_DATA_DIR, else ../shared/data)."""
    path = _data_dir()
    if not os.path.isdir(path):
        pytest.skip('course data not found at %s (set LAB4_DATA_DIR)' % path)
    return path


@pytest.fixture(scope='session')
def lab4_bag(course_data):
    return os.path.join(course_data, 'lab4.bag')


@pytest.fixture(scope='session')
def lying_gps():
    """A SimRobot type whose GPS is 7 m off: a maze controller that steered or localized by the GPS
    would do something else with it (test_task1, test_task2)."""
    from lab4.maze.sim_robot import SimRobot

    class LyingGps(SimRobot):
        def get_gps(self):
            x, y, z = super(LyingGps, self).get_gps()
            return x + 7.0, y - 3.0, z
    return LyingGps


@pytest.fixture
def fairis(capsys, tmp_path):
    """fairis(*args) -> (exit status, stdout, stderr) of `rosrun lab4 fairis ARGS --log tmp/run.csv`,
    run in this process (test/fairis, test/test_examples.py)."""
    from lab4.fairis.runner import main

    def run(*args):
        try:
            status = main(list(args) + ['--log', str(tmp_path / 'run.csv')])
        except SystemExit as end:
            status = end.code
        out, err = capsys.readouterr()
        return status, out, err
    return run
