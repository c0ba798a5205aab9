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


class _Publisher(object):
    def __init__(self, *args, **kwargs):
        self.sent = []

    def get_num_connections(self):
        return 1

    def publish(self, msg):
        self.sent.append(msg)


@pytest.mark.parametrize('model', ['rosbot', 'hambot'])
def test_the_robot_is_drawn_at_its_own_footprint(monkeypatch, model):
    import rospy
    from lab4.maze.robots import robot_model
    from lab4.maze.world import StartPose
    from lab4.nodes.maze_markers import MazeMarkers
    monkeypatch.setattr(rospy, 'Publisher', _Publisher)
    radius = robot_model(model).footprint_radius
    markers = MazeMarkers(load_world('task1'), 'world', radius)
    markers.publish_dynamic(StartPose(0.0, 0.0, 0.0), rospy.Time(1))
    body = markers.pub_robot.sent[-1].markers[0]
    assert (body.scale.x, body.scale.y) == (2 * radius, 2 * radius)
