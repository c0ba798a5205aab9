"""The example controllers in examples/ run through `rosrun lab4 fairis`, in this process, and every
cell each of them claims to know is checked against where the simulator had the robot (the run log)."""
import csv
import os
import re

import pytest

from lab4.common.paths import package_path

ROSBOT_TASK1 = package_path('examples', 'rosbot', 'lab4_task1.py')
ROSBOT_TASK2 = package_path('examples', 'rosbot', 'lab4_task2.py')
HAMBOT_TASK1 = package_path('examples', 'hambot', 'lab4_task1.py')
HAMBOT_TASK2 = package_path('examples', 'hambot', 'lab4_task2.py')
HAMBOT_MY_ROBOT = package_path('examples', 'hambot', 'my_robot.py')
SUMMARY = re.compile(r'^fairis: (\S+) returned; simulated ([\d.]+) s, collisions (\d+), cells visited (\d+) of 25, ')


def true_cells(log):
    """{time (s, 2 decimals as the examples print it): cell} from the run log."""
    with open(log) as f:
        return {'%.2f' % float(row['time_s']): int(row['cell']) for row in csv.DictReader(f)}


def run(fairis, tmp_path, *args):
    status, out, err = fairis(*args)
    assert status == 0 and err == '', err
    match = SUMMARY.match(out.splitlines()[-1])
    assert match, out.splitlines()[-1]
    return out, true_cells(tmp_path / 'run.csv'), int(match.group(3)), int(match.group(4))


def claims(out, pattern):
    """[(time, cell claimed)] of the printed lines matching `pattern` (groups: time, cell)."""
    return [(m.group(1), int(m.group(2))) for m in re.finditer(pattern, out, re.M)]


@pytest.mark.parametrize('start', ['random', 'cell:7', 'cell:19'])
def test_rosbot_task1(fairis, tmp_path, start):
    out, truth, collisions, visited = run(fairis, tmp_path, ROSBOT_TASK1, '--start', start)
    assert out.splitlines()[0].startswith('fairis: lab4_task1.py on the RosBot (the controller uses ')
    estimates = claims(out, r'^t = +([\d.]+) s  estimate .* -> cell +(\d+) ')
    assert len(estimates) >= 25 and all(truth[t] == cell for t, cell in estimates)
    assert (collisions, visited) == (0, 25)
    assert os.path.getsize(tmp_path / 'run_figure1.png') > 10000           # plt.show() saved the plot


@pytest.mark.parametrize('start', ['random', 'cell:3', 'cell:25'])
def test_hambot_task1_with_its_own_my_robot(fairis, tmp_path, start):
    out, truth, collisions, visited = run(fairis, tmp_path, HAMBOT_TASK1, '--my-robot', HAMBOT_MY_ROBOT,
                                          '--start', start, '--noise', 'noisy')
    assert 'on the HamBot (my_robot.py defines class MyRobot(HamBot))' in out.splitlines()[0]
    estimates = claims(out, r'^t = +([\d.]+) s  cell +(\d+) \(P')
    assert len(estimates) >= 25 and all(truth[t] == cell for t, cell in estimates)
    start_cell = min(truth.items(), key=lambda item: float(item[0]))[1]
    assert re.search(r'^back at the start .*: estimated cell %d ' % start_cell, out, re.M)   # after teleport_robot
    assert (collisions, visited) == (0, 25)


@pytest.mark.parametrize('start', ['random', 'cell:1', 'cell:16'])
def test_rosbot_task2(fairis, tmp_path, start):
    out, truth, collisions, visited = run(fairis, tmp_path, ROSBOT_TASK2, '--start', start)
    sure = [(t, cell) for t, cell, p in re.findall(r'^t = +([\d.]+) s  walls \d{4}  best cell +(\d+) \(P = ([\d.]+)\)',
                                                   out, re.M) if float(p) >= 0.8]
    assert all(truth[t] == int(cell) for t, cell in sure)
    assert len({cell for _, cell in sure}) >= 15
    assert collisions == 0 and visited >= 15


@pytest.mark.parametrize('start', ['random', 'cell:7', 'cell:21'])
def test_hambot_task2(fairis, tmp_path, start):
    out, truth, collisions, visited = run(fairis, tmp_path, HAMBOT_TASK2, '--start', start, '--seed', '3')
    assert 'from fairis_tools' not in out    # its maze_map came from its folder without a word
    sure = claims(out, r'^t = +([\d.]+) s  walls \S*\s+cell +(\d+)  P = [\d.]+  \(sure\)')
    assert all(truth[t] == cell for t, cell in sure) and len({cell for _, cell in sure}) >= 15
    assert collisions == 0 and visited >= 15
    true_xy = re.search(r'true position \(([-\d.]+), ([-\d.]+)\), GPS \[\'([-\d.]+)\', \'([-\d.]+)\'\]', out)
    assert true_xy.group(1, 2) == true_xy.group(3, 4)                   # the HamBot's GPS sits at its centre
