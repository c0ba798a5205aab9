import numpy as np
import pytest

from lab4.maze.robots import HAMBOT, ROSBOT
from lab4.maze.sim_robot import SimRobot
from lab4.maze.world import World, load_world, parse_fairis_xml, wall_string
from lab4.tasks.log import TaskReport
from lab4.tasks.navigation import BlockedMove
from lab4.tasks.task2 import (BATCH_COLUMNS, LOG_COLUMNS, Task2Controller, Task2Settings,
                              converged_entry, evaluate, log_row, plot_run, reachable_cells)
from ring_maze import ring_maze


class Collect(TaskReport):
    def __init__(self):
        self.lines, self.entries = [], []

    def line(self, text):
        self.lines.append(text)

    def entry(self, entry):
        self.entries.append(entry)


def run(world='task2', start='cell:13', noise='default', seed=0, model=ROSBOT):
    robot = SimRobot.from_world(world, start=start, noise=noise, seed=seed, model=model)
    report = Collect()
    result = Task2Controller(robot, robot.sim.world, report).run()
    return robot, report, result


@pytest.mark.parametrize('start', [1, 7, 13, 20, 25])
def test_full_run_localizes_without_collisions(start):
    robot, report, result = run(start='cell:%d' % start)
    truth = [e.gps_cell for e in result.entries]
    assert truth[0] == start
    assert len(set(truth)) >= 15 and result.distinct_cells == len(set(truth))
    assert robot.get_collision_count() == 0 and result.collisions == 0
    assert all(e.gps_cell in e.measurement_best for e in result.entries)
    assert result.converged_entry is not None
    assert result.entries[-1].posterior_best == [truth[-1]]
    assert result.finished
    assert report.lines[-1].startswith('TASK 2 FINISHED: %d distinct cells, 0 collisions, filter converged to cell %d'
                                       % (result.distinct_cells, truth[-1]))
    assert report.entries == result.entries


@pytest.mark.parametrize('start', [1, 13, 22])
def test_the_hambot_localizes_without_collisions_at_its_own_speeds(start, caplog):
    robot, _, result = run(start='cell:%d' % start, model=HAMBOT)
    truth = [e.gps_cell for e in result.entries]
    assert result.finished and len(set(truth)) >= 15 and result.collisions == 0
    assert all(e.gps_cell in e.measurement_best for e in result.entries)
    assert result.converged_entry is not None and result.entries[-1].posterior_best == [truth[-1]]
    assert not [r for r in caplog.records if 'clamped' in r.getMessage()]   # never beyond 20 rad/s


def test_relative_map_agrees_with_the_true_cells():
    robot, _, result = run(start='cell:8')
    world = robot.sim.world
    x0, y0 = world.cell_center(8)
    for e in result.entries:
        x, y = world.cell_center(e.gps_cell)
        assert e.relative_cell == (int(round(x - x0)), int(round(y - y0)))


def test_revisits_only_back_out_of_dead_ends():
    robot, _, result = run(start='cell:1')
    world = robot.sim.world
    seen = set()
    for prev, e in zip(result.entries, result.entries[1:]):
        seen.add(prev.gps_cell)
        if e.gps_cell in seen:
            unvisited = [c for _, c in world.open_neighbours(prev.gps_cell) if c not in seen]
            assert not unvisited, 'left cell %d for a visited one while %s was open' % (prev.gps_cell, unvisited)


def test_every_entry_prints_both_grids_and_the_maxima():
    robot, report, result = run(start='cell:22')
    text = '\n'.join(report.lines)
    assert text.count('measurement only, P(cell | z):') == len(result.entries)
    assert text.count('measurement maxima (') == len(result.entries)
    assert text.count('filter best: ') == len(result.entries)
    first = result.entries[0]
    assert 'measurement maxima (14): 2 3 4 8 9 12 13 14 17 18 19 22 23 24' in text   # 22 is a 0101 corridor
    assert first.measurement.sum() == pytest.approx(1.0)


def test_gps_is_never_used_for_control(lying_gps):
    honest = SimRobot.from_world('task2', start='cell:9')
    lied = lying_gps.from_world('task2', start='cell:9')
    a = Task2Controller(honest, honest.sim.world).run()
    b = Task2Controller(lied, lied.sim.world).run()
    assert [e.gps_cell for e in b.entries] == [None] * len(b.entries)     # outside the arena every time
    assert [(e.moved, e.relative_cell, list(e.walls), e.posterior_best) for e in b.entries] == \
        [(e.moved, e.relative_cell, list(e.walls), e.posterior_best) for e in a.entries]
    assert b.sim_time == a.sim_time and b.entries[-1].posterior.tolist() == a.entries[-1].posterior.tolist()


def test_noisy_profile_run_is_collision_free_and_seeded():
    _, report_a, a = run(start='cell:16', noise='noisy', seed=5)
    _, report_b, b = run(start='cell:16', noise='noisy', seed=5)
    assert a.collisions == 0
    assert report_a.lines == report_b.lines


SMALL = ('<world>'
         '<wall x1="0" y1="0" x2="3" y2="0"/><wall x1="0" y1="2" x2="3" y2="2"/>'
         '<wall x1="0" y1="0" x2="0" y2="2"/><wall x1="3" y1="0" x2="3" y2="2"/>'
         '<wall x1="1" y1="1" x2="3" y2="1"/></world>')


def test_world_with_walls_only_and_fewer_reachable_cells_than_the_target():
    world = parse_fairis_xml(SMALL, name='small')     # no starts, no landmarks
    assert not world.starts and not world.landmarks
    robot, report, result = run(world=world, start='cell:6')
    assert result.distinct_cells == 6 and result.collisions == 0
    assert result.finished
    assert result.entries[-1].posterior_best == [result.entries[-1].gps_cell]
    assert report.lines[-1].startswith('TASK 2 FINISHED: 6 distinct cells (all reachable), 0 collisions')


@pytest.fixture(scope='module')
def ring17():
    return ring_maze(17)


def test_the_17x17_grid_is_numbered_row_major_from_the_north_west(ring17):
    assert (ring17.rows, ring17.cols, ring17.n_cells) == (17, 17, 289)
    assert [ring17.cell_at(s.x, s.y) for s in ring17.starts] == [1, 17, 273, 289]
    assert ring17.cell_center(1) == pytest.approx((-8.0, 8.0)) and ring17.cell_center(289) == pytest.approx((8.0, -8.0))
    assert wall_string(ring17.wall_table[1 - 1]) == '1100' and wall_string(ring17.wall_table[2 - 1]) == '0101'


@pytest.mark.parametrize('start', [1, 2, 3, 4])
def test_every_start_of_a_17x17_maze_of_long_corridors_converges_under_the_rules(ring17, start):
    robot = SimRobot.from_world(ring17, start='index:%d' % (start - 1))
    result = Task2Controller(robot, ring17).run()
    truth = [e.gps_cell for e in result.entries]
    assert result.finished and result.collisions == 0 and len(set(truth)) >= 15
    assert result.converged_entry is not None and result.entries[-1].posterior_best == [truth[-1]]
    seen = set()
    for prev, e in zip(result.entries, result.entries[1:]):     # revisits only out of dead ends
        seen.add(prev.gps_cell)
        assert e.gps_cell not in seen or not [c for _, c in ring17.open_neighbours(prev.gps_cell) if c not in seen]
    # From the top corners the first 15 cells lie along a corridor like the bottom one: the
    # filter is not yet confident there, so the robot explores on to the corridor's end.
    if start in (1, 2):
        assert len(set(truth)) == 17 and result.entries[14].posterior.max() < 0.9


def test_exploration_ends_at_max_cells_when_the_filter_never_gets_confident(ring17):
    robot = SimRobot.from_world(ring17, start='index:0')
    result = Task2Controller(robot, ring17, settings=Task2Settings(confident_peak=1.0, max_cells=16)).run()
    assert result.finished and result.distinct_cells == 16


@pytest.mark.parametrize('settings, message', [
    (Task2Settings(max_cells=10), 'max_cells must be at least min_cells (15), got 10'),
    (Task2Settings(confident_peak=1.5), 'confident_peak must be in [0, 1], got 1.5'),
])
def test_bad_exploration_settings_are_refused(ring17, settings, message):
    with pytest.raises(ValueError) as err:
        Task2Controller(SimRobot.from_world(ring17, start='index:0'), ring17, settings=settings)
    assert str(err.value) == message


def test_converged_entry_needs_a_unique_correct_best_to_the_end():
    class E(object):
        def __init__(self, index, best, truth):
            self.index, self.posterior_best, self.gps_cell = index, best, truth
    assert converged_entry([E(1, [2, 3], 2), E(2, [4], 4), E(3, [5], 5)]) == 2
    assert converged_entry([E(1, [2], 2), E(2, [4], 3), E(3, [5], 5)]) == 3
    assert converged_entry([E(1, [2], 2), E(2, [4, 5], 4)]) is None


def test_a_run_cut_short_says_not_finished():
    robot = SimRobot.from_world('task2', start='cell:13', max_time=5.0)
    report = Collect()
    result = Task2Controller(robot, robot.sim.world, report).run()
    assert not result.finished and result.reason == 'simulation ended'
    assert report.lines[-1].startswith('TASK 2 NOT FINISHED: ')
    assert report.lines[-1].endswith('(simulation ended)')


def test_batch_row_of_a_run():
    robot, _, result = run(start='cell:5')
    row = evaluate(robot.sim.world, result)
    assert tuple(row) == BATCH_COLUMNS
    assert row['start_cell'] == 5 and row['distinct_cells'] >= 15 and row['reachable_cells'] == 25
    assert row['revisits'] == len(result.entries) - row['distinct_cells']
    assert row['collisions'] == 0 and row['truth_in_maxima_every_entry'] == 'true'
    assert row['converged_entry'] == result.converged_entry and row['sim_time_s'] > 0


def test_reachable_cells_follow_the_walls():
    world = parse_fairis_xml(SMALL.replace('x1="1" y1="1"', 'x1="0" y1="1"'), name='split')
    assert reachable_cells(world, 1) == 3 and reachable_cells(world, 5) == 3


def test_log_rows_carry_every_column():
    _, _, result = run(start='cell:3')
    rows = [log_row(e) for e in result.entries]
    assert all(tuple(r) == LOG_COLUMNS for r in rows)
    assert rows[0]['walls'] == '0101' and rows[0]['moved'] == '' and rows[0]['gps_cell'] == 3
    assert rows[-1]['estimate_correct'] is True and rows[-1]['posterior_best'] == str(rows[-1]['gps_cell'])


def test_plots_are_written(tmp_path):
    robot, _, result = run(start='cell:9')
    plot_run(robot.sim.world, result.entries, str(tmp_path / 'series.png'), str(tmp_path / 'xy.png'))
    for name in ('series.png', 'xy.png'):
        with open(str(tmp_path / name), 'rb') as f:
            assert f.read(8) == b'\x89PNG\r\n\x1a\n'


def blocking(controller, blocked):
    """Make the navigator report BlockedMove for every move whose (true start cell, direction) is in
    `blocked`, as it does when its forward lidar sees something in the way."""
    move, world, robot = controller.navigator.move, controller.world, controller.robot

    def guarded(direction, *args, **kwargs):
        if (world.cell_at(*robot.get_gps()[:2]), direction) in blocked:
            raise BlockedMove('test')
        return move(direction, *args, **kwargs)
    controller.navigator.move = guarded


def test_a_blocked_way_forward_is_dropped_and_exploration_goes_on():
    robot = SimRobot.from_world('task2', start='cell:13')
    controller = Task2Controller(robot, robot.sim.world, Collect())
    blocking(controller, {(13, 'W')})       # from 13 facing north it would go west first
    result = controller.run()
    truth = [e.gps_cell for e in result.entries]
    assert truth[:2] == [13, 14] and result.finished and len(set(truth)) >= 15


def test_a_blocked_way_back_ends_the_run():
    robot = SimRobot.from_world('task2', start='cell:8')
    controller = Task2Controller(robot, robot.sim.world, Collect())
    blocking(controller, {(7, 'E')})        # 7 is the dead end west of 8: its only way out
    result = controller.run()
    assert not result.finished and result.reason == 'the way back is blocked'
    assert result.entries[-1].gps_cell == 7 and result.collisions == 0


def test_landmarks_are_used_when_the_world_has_them():
    # The open Task 1 arena: walls alone tie the 9 inner cells (0000); the landmarks single it out.
    robot, report, result = run(world='task1', start='cell:13')
    first = result.entries[0]
    assert np.isfinite(first.landmarks).all()
    assert first.measurement_best == [13] and result.converged_entry == 1
    assert result.finished and result.collisions == 0
    assert any(line.startswith('landmark distances: yellow ') for line in report.lines)


def test_maze8_with_corner_landmarks():
    task1, task2 = load_world('task1'), load_world('task2')
    world = World(task2.walls, task1.landmarks, task2.starts, name='maze8+landmarks')
    robot, _, result = run(world=world, start='cell:19')
    assert result.finished and result.converged_entry is not None
    assert all(e.gps_cell in e.measurement_best for e in result.entries)


def test_a_grid_the_walls_do_not_enclose_is_refused():
    robot = SimRobot.from_world('open_world', start='cell:5')
    with pytest.raises(ValueError, match=r'^open_world: the cell grid is open to the east and south \(no wall '
                                         r'along its edge there\); Task 2 explores by the walls and needs a maze '
                                         r'they enclose$'):
        Task2Controller(robot, robot.sim.world)


def test_bad_settings_are_refused():
    robot = SimRobot.from_world('task2', start='cell:1')
    with pytest.raises(ValueError):
        Task2Controller(robot, robot.sim.world, settings=Task2Settings(min_cells=0))
    with pytest.raises(ValueError):
        Task2Controller(robot, robot.sim.world, settings=Task2Settings(p_move=1.5))
