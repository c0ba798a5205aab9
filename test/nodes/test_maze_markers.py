"""maze_markers' wall boxes: every wall drawn at its own width and length, as the simulator has it."""
import numpy as np
import pytest

from lab4.maze.ray_casting import wall_edges
from lab4.maze.world import load_world
from lab4.nodes.maze_markers import wall_box


@pytest.mark.parametrize('name', ['thick_walls', 'task2', 'off_lattice'])
def test_wall_boxes_are_the_simulated_rectangles(name):
    world = load_world(name)
    edges = wall_edges(world.walls).reshape(4, len(world.walls), 4)    # side k of every wall in block k
    for i, wall in enumerate(world.walls):
        x, y, yaw, length, width = wall_box(wall)
        along, across = np.array([np.cos(yaw), np.sin(yaw)]), np.array([-np.sin(yaw), np.cos(yaw)])
        corners = [np.array([x, y]) + a * 0.5 * length * along + b * 0.5 * max(wall.width, 0.02) * across
                   for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
        if wall.width >= 0.02:
            drawn = sorted(tuple(np.round(c, 9)) for c in corners)
            assert drawn == sorted(tuple(np.round(c, 9)) for c in edges[:, i, 0:2])
        assert width == max(wall.width, 0.02)


def test_a_1_m_wall_is_drawn_1_m_thick():
    wall = load_world('thick_walls').walls[0]          # north boundary, (-3.5, 3)-(3.5, 3), 1 m
    assert wall_box(wall) == (0.0, 3.0, 0.0, 8.0, 1.0)
