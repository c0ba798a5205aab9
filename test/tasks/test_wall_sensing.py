import numpy as np
import pytest

from lab4.maze.robots import HAMBOT, ROSBOT
from lab4.maze.sim_robot import SimRobot
from lab4.maze.world import DIRECTIONS, wall_string
from lab4.tasks.wall_sensing import direction_rays, observe_walls, wall_threshold


def read_at(robot, x, y, theta):
    robot.teleport_robot(x, y, theta=theta)
    robot.step()
    return observe_walls(robot.get_lidar_range_image(), robot.get_compass_reading(), 1.0)


@pytest.mark.parametrize('model', [ROSBOT, HAMBOT], ids=lambda m: m.name)
@pytest.mark.parametrize('heading_deg', [0, 90, 180, 270])
def test_observed_walls_equal_the_wall_table_at_every_cell_of_maze8(heading_deg, model):
    robot = SimRobot.from_world('task2', start='cell:1', model=model)
    world = robot.sim.world
    for cell in range(1, world.n_cells + 1):
        obs = read_at(robot, *world.cell_center(cell), theta=np.radians(heading_deg))
        assert wall_string(obs.walls) == world.wall_string(cell), 'cell %d facing %d' % (cell, heading_deg)
        assert np.all(np.abs(obs.distances[obs.walls] - 0.494) < 0.02)


def test_diagonal_heading_and_offset_from_the_centre():
    robot = SimRobot.from_world('task2', start='cell:1')
    world = robot.sim.world
    for cell in (6, 11, 20, 25):
        x, y = world.cell_center(cell)
        obs = read_at(robot, x + 0.15, y - 0.1, np.radians(37.0))
        assert wall_string(obs.walls) == world.wall_string(cell)


def test_noisy_lidar_still_reads_the_walls():
    robot = SimRobot.from_world('task2', start='cell:1', noise='noisy', seed=4)
    world = robot.sim.world
    wrong = 0
    for cell in range(1, world.n_cells + 1):
        obs = read_at(robot, *world.cell_center(cell), theta=np.pi / 2)
        wrong += wall_string(obs.walls) != world.wall_string(cell)
    assert wrong == 0


def test_direction_rays_follow_the_compass():
    # Facing east (0 degrees) the forward ray 400 points east and the left ray 200 north.
    rays = direction_rays(0.0, ROSBOT.lidar_rays)
    assert 400 in rays['E'] and 200 in rays['N'] and 600 in rays['S']
    assert 0 in rays['W'] and ROSBOT.lidar_rays - 1 in rays['W']
    # Facing north the forward ray points north.
    assert 400 in direction_rays(90.0, ROSBOT.lidar_rays)['N']
    assert all(len(r) >= 15 for r in direction_rays(123.0, ROSBOT.lidar_rays).values())
    # The HamBot's 360 rays: 180 forward, 90 left, 270 right, 0 backwards.
    rays = direction_rays(0.0, HAMBOT.lidar_rays)
    assert 180 in rays['E'] and 90 in rays['N'] and 270 in rays['S'] and 0 in rays['W']
    assert all(len(r) >= 7 for r in direction_rays(123.0, HAMBOT.lidar_rays).values())


def test_threshold_and_missing_returns():
    assert wall_threshold(1.0) == 1.0
    ranges = np.full(ROSBOT.lidar_rays, np.inf)
    obs = observe_walls(ranges, 90, 1.0)
    assert not obs.walls.any() and len(obs.walls) == len(DIRECTIONS)
    ranges[:] = np.nan
    assert not observe_walls(ranges, 90, 1.0).walls.any()
    with pytest.raises(ValueError):
        observe_walls([1.0, 2.0], 0, 1.0)
