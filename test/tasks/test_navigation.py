import math

import pytest

from lab4.maze.robots import HAMBOT, ROSBOT
from lab4.maze.sim_robot import SimRobot
from lab4.maze.simulation import MazeSimulation
from lab4.maze.world import Wall, World, load_world
from lab4.tasks.navigation import (BlockedMove, CellNavigator, HeadingTracker, SimulationEnded,
                                   angle_diff, direction_heading, nearest_direction)


@pytest.fixture(scope='module')
def task1():
    return load_world('task1')


def robot_in(world, cell, theta=math.pi / 2, noise='default', seed=0, max_time=None, model=ROSBOT):
    x, y = world.cell_center(cell)
    return SimRobot(MazeSimulation(world, (x, y, theta), seed=seed, noise=noise, max_time=max_time, model=model))


BOTH = pytest.mark.parametrize('model', [ROSBOT, HAMBOT], ids=lambda m: m.name)


def test_angles():
    assert angle_diff(10, 350) == 20 and angle_diff(350, 10) == -20 and angle_diff(180, 0) == -180
    assert nearest_direction(44) == 'E' and nearest_direction(46) == 'N' and nearest_direction(359) == 'E'
    assert direction_heading('S') == 270.0 and direction_heading(-90) == 270.0
    with pytest.raises(ValueError):
        direction_heading('up')


@BOTH
@pytest.mark.parametrize('direction,target', [('N', 8), ('E', 14), ('S', 18), ('W', 12)])
def test_move_ends_centred_in_the_neighbour(task1, direction, target, model):
    robot = robot_in(task1, 13, model=model)
    nav = CellNavigator(robot)
    nav.move(direction)
    x, y = robot.sim.x, robot.sim.y
    cx, cy = task1.cell_center(target)
    assert task1.cell_at(x, y) == target
    assert math.hypot(x - cx, y - cy) < 0.01
    assert abs(angle_diff(math.degrees(robot.sim.theta), direction_heading(direction))) < 0.6
    assert robot.get_collision_count() == 0


@pytest.mark.parametrize('noise', ['default', 'noisy'])
def test_a_long_tour_stays_centred_without_collisions(task1, noise):
    robot = robot_in(task1, 21, noise=noise, seed=4)
    nav = CellNavigator(robot)
    cell = 21
    tour = 'NNNNEEEESSSSWWWNNNEESSWWWS' * 2      # a loop back to 21, twice
    for d in tour:
        nav.move(d)
        cell = task1.neighbour(cell, d)
        assert task1.cell_at(robot.sim.x, robot.sim.y) == cell
    cx, cy = task1.cell_center(cell)
    assert math.hypot(robot.sim.x - cx, robot.sim.y - cy) < (0.01 if noise == 'default' else 0.06)
    assert robot.get_collision_count() == 0


def test_drive_several_cells_reports_each_centre(task1):
    robot = robot_in(task1, 21)
    nav = CellNavigator(robot)
    passed = []
    nav.move('N', cells=4, on_cell=lambda k: passed.append((k, task1.cell_at(robot.sim.x, robot.sim.y))))
    assert passed == [(1, 16), (2, 11), (3, 6)]
    assert task1.cell_at(robot.sim.x, robot.sim.y) == 1


def test_a_true_return_of_on_cell_ends_the_drive_at_the_next_centre(task1):
    robot = robot_in(task1, 21)
    nav = CellNavigator(robot)
    passed = []
    nav.move('N', cells=4, on_cell=lambda k: passed.append(k) or k == 1)
    assert passed == [1]
    assert math.hypot(robot.sim.x - task1.cell_center(11)[0], robot.sim.y - task1.cell_center(11)[1]) < 0.01
    assert nav.travelled == pytest.approx(2.0, abs=0.01)


@BOTH
@pytest.mark.parametrize('degrees', [90.0, -90.0])
def test_an_arc_turns_a_quarter_on_the_move_at_the_wheel_cap(task1, degrees, model, caplog):
    """A drive that does not brake runs into a quarter circle of half a cell: it ends on the
    middle of the next edge, facing the new way, still moving, faster than stopping to turn."""
    robot = robot_in(task1, 18, model=model)
    nav = CellNavigator(robot)
    start = robot.get_time()
    nav.drive(0.5, brake=False)                   # to the middle of the edge between 18 and 13
    speeds = []
    turned = nav.arc(degrees, 0.5, on_step=lambda n, t: speeds.append(max(abs(robot.sim.left),
                                                                        abs(robot.sim.right))) and False)
    west = degrees > 0                            # a left turn from facing north
    assert turned == pytest.approx(degrees, abs=0.5)
    assert robot.sim.x == pytest.approx(-0.5 if west else 0.5, abs=0.01)
    assert robot.sim.y == pytest.approx(0.0, abs=0.01)
    assert nav.facing == ('W' if west else 'E')
    assert max(speeds) == pytest.approx(model.max_wheel_velocity)       # the outer wheel at the cap
    assert robot.sim.left != 0.0 or robot.sim.right != 0.0              # still moving
    assert not [r for r in caplog.records if 'clamped' in r.getMessage()]
    arc_time = robot.get_time() - start
    other = robot_in(task1, 18, model=model)
    stop_and_turn = CellNavigator(other)
    stop_and_turn.move('N')
    stop_and_turn.turn_to('W' if west else 'E')
    stop_and_turn.drive(0.5)
    assert arc_time < other.get_time() - 0.2
    assert robot.get_collision_count() == 0


def test_an_arc_brakes_on_the_circle_when_told(task1):
    robot = robot_in(task1, 18)
    nav = CellNavigator(robot)
    nav.drive(0.5, brake=False)
    turned = nav.arc(90.0, 0.5, on_step=lambda n, t: t >= 30.0)
    assert 30.0 < turned < 60.0
    assert robot.sim.left == 0.0 and robot.sim.right == 0.0
    r = math.hypot(robot.sim.x + 0.5, robot.sim.y + 0.5)            # the circle's centre (-0.5, -0.5)
    assert r == pytest.approx(0.5, abs=0.01)


def test_clear_ahead_sees_a_wall_end_beside_the_drives_centre_line():
    """A wall that ends where the robot's centre line passes: the forward median sees far past it,
    the footprint's strip does not."""
    box = [Wall(-1.5, 1.5, 1.5, 1.5, 0.012), Wall(1.5, 1.5, 1.5, -1.5, 0.012),
           Wall(1.5, -1.5, -1.5, -1.5, 0.012), Wall(-1.5, -1.5, -1.5, 1.5, 0.012)]
    world = World(box + [Wall(0.04, 0.5, 1.5, 0.5, 0.012)], name="half wall")
    robot = robot_in(world, 2, theta=-math.pi / 2)     # cell 2 (0, 1), facing south
    nav = CellNavigator(robot)
    assert nav.front_range() > 1.0                      # the rays straight south pass the end
    assert not nav.clear_ahead('S', 1.0)
    assert nav.clear_ahead('W', 1.0) and nav.clear_ahead('E', 1.0)
    assert not nav.clear_ahead('N', 1.0)                # the boundary, half a cell away
    assert nav.clear_ahead('S', 0.25)                   # the wall is beyond a short drive


def test_rotate_full_turn_and_early_stop(task1):
    robot = robot_in(task1, 13, theta=0.0)
    nav = CellNavigator(robot)
    turned = nav.rotate(360.0)
    assert turned == pytest.approx(360.0, abs=0.5)
    assert abs(angle_diff(math.degrees(robot.sim.theta), 0.0)) < 0.6
    steps = []
    nav.rotate(-360.0, on_step=lambda n: steps.append(n.heading) or len(steps) == 3)
    assert len(steps) == 3 and nav.facing in ('E', 'S')


def test_turns_take_the_short_way(task1):
    robot = robot_in(task1, 13, theta=0.0)
    nav = CellNavigator(robot)
    start = robot.get_time()
    nav.turn_to('S')
    quarter = robot.get_time() - start
    assert abs(angle_diff(math.degrees(robot.sim.theta), 270.0)) < 0.6
    start = robot.get_time()
    nav.turn_to('N')
    assert robot.get_time() - start > quarter      # a half turn takes longer than a quarter


def test_driving_into_a_wall_is_refused(task1):
    robot = robot_in(task1, 1)
    nav = CellNavigator(robot)
    with pytest.raises(BlockedMove):
        nav.move('N')
    assert robot.get_collision_count() == 0
    assert task1.cell_at(robot.sim.x, robot.sim.y) == 1


def test_end_of_simulation_raises(task1):
    robot = robot_in(task1, 13, max_time=0.5)
    nav = CellNavigator(robot)
    with pytest.raises(SimulationEnded):
        nav.move('N')


def test_the_navigator_takes_the_robots_limits(task1):
    nav = CellNavigator(robot_in(task1, 13, model=HAMBOT))
    assert nav.max_wheel == HAMBOT.max_wheel_velocity == 20.0
    assert nav.clearance == pytest.approx(HAMBOT.footprint_radius + 0.13)
    assert CellNavigator(robot_in(task1, 13)).max_wheel == ROSBOT.max_wheel_velocity


@BOTH
def test_heading_tracker_follows_the_encoders_and_the_compass(task1, model):
    # The RosBot's four encoders, two a side, or the HamBot's two, each with its own radius and axle.
    robot = robot_in(task1, 13, theta=math.radians(90.3), model=model)
    tracker = HeadingTracker(robot, gain=0.25)
    assert tracker.heading == 90.0
    robot.set_left_motors_velocity(-5.0)
    robot.set_right_motors_velocity(5.0)
    for _ in range(20):
        robot.step()
        tracker.update()
    assert abs(angle_diff(tracker.heading, math.degrees(robot.sim.theta))) < 0.5
    assert tracker.distance == pytest.approx(0.0, abs=1e-9)


class NoLidar(object):
    """A robot whose lidar must not be read: Task 1 moves on encoders and compass only."""

    def __init__(self, robot):
        self._robot = robot

    def get_lidar_range_image(self):
        raise AssertionError('the lidar was read')

    def __getattr__(self, name):
        return getattr(self._robot, name)


@pytest.mark.parametrize('noise, bound', [('default', 0.01), ('noisy', 0.1)])
def test_encoders_and_compass_only_tour(task1, noise, bound):
    robot = robot_in(task1, 21, noise=noise, seed=4)
    nav = CellNavigator(NoLidar(robot), lidar=False)
    cell, worst = 21, 0.0
    for d in 'NNNNESSSSENNNNESSSSENNNN':      # Task 1's lawnmower over the 5x5: every cell once
        nav.move(d)
        cell = task1.neighbour(cell, d)
        cx, cy = task1.cell_center(cell)
        worst = max(worst, math.hypot(robot.sim.x - cx, robot.sim.y - cy))
    assert cell == 5
    assert worst < bound
    assert robot.get_collision_count() == 0


@BOTH
def test_moves_down_a_corridor_longer_than_the_lidar_range_stay_centred(model):
    # 20 cells of a one-cell corridor: the wall ahead is beyond the 12 m lidar for the first
    # moves, where the forward rays, a compass degree off, graze the side walls 10 to 12 m ahead.
    world = World([Wall(-10, -0.5, 10, -0.5, 0.012), Wall(-10, 0.5, 10, 0.5, 0.012),
                   Wall(-10, -0.5, -10, 0.5, 0.012), Wall(10, -0.5, 10, 0.5, 0.012)])
    robot = SimRobot(MazeSimulation(world, (9.5, 0.0, math.pi), seed=2, noise='noisy', model=model))
    nav = CellNavigator(robot)
    for k in range(1, 16):
        nav.move('W')
        assert abs(robot.sim.x - (9.5 - k)) < 0.08 and abs(robot.sim.y) < 0.08
    assert robot.get_collision_count() == 0
