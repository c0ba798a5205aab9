import math

import pytest

from lab4.maze.camera import FIELD_OF_VIEW, LENS_OFFSET, Camera
from lab4.maze.ray_casting import wall_edges
from lab4.maze.world import Landmark, Wall, World, load_world


def box_world(extra_walls=(), landmarks=()):
    walls = [Wall(-3, -3, 3, -3, 0.012), Wall(3, -3, 3, 3, 0.012), Wall(3, 3, -3, 3, 0.012),
             Wall(-3, 3, -3, -3, 0.012)] + list(extra_walls)
    return World(walls, landmarks)


RED = Landmark(2.0, 0.5, 2.0, (1.0, 0.0, 0.0), 0.25)


def see(world, x, y, theta):
    return Camera().recognise(x, y, theta, world.landmarks, wall_edges(world.walls))


def test_landmark_ahead_reports_axis_position_and_colour():
    objects = see(box_world(landmarks=[RED]), 0.0, 0.0, 0.0)
    assert len(objects) == 1
    obj = objects[0]
    assert obj.position[0] == pytest.approx(2.0 - LENS_OFFSET)      # depth to the axis
    assert obj.position[1] == pytest.approx(0.5)                    # left
    assert obj.getColors() == [1.0, 0.0, 0.0]
    assert obj.size == (0.5, 2.0)
    u, v = obj.getPositionOnImage()
    assert u < 320                                                  # left of the image centre
    focal = 320 / math.tan(FIELD_OF_VIEW / 2)
    assert u == pytest.approx(320 - focal * 0.5 / (2.0 - LENS_OFFSET), abs=1.0)
    # Width: between the projections of the two rays tangent to the cylinder.
    bearing, half = math.atan2(0.5, 2.0 - LENS_OFFSET), math.asin(0.25 / math.hypot(2.0 - LENS_OFFSET, 0.5))
    width = focal * (math.tan(bearing + half) - math.tan(bearing - half))
    assert obj.getSizeOnImage()[0] == pytest.approx(width, abs=1.0)


def test_landmark_behind_a_wall_is_not_recognised():
    wall = Wall(1.0, -1.0, 1.0, 2.0, 0.012)                         # between robot and landmark
    assert see(box_world([wall], [RED]), 0.0, 0.0, 0.0) == []
    assert len(see(box_world([], [RED]), 0.0, 0.0, 0.0)) == 1


def test_landmark_outside_the_field_of_view_is_not_recognised():
    world = box_world(landmarks=[RED])
    assert see(world, 0.0, 0.0, math.pi) == []                       # behind
    assert see(world, 0.0, 0.0, math.radians(-60)) == []             # far to the left of view
    # Axis just outside the view but the rim still inside: partly visible, so reported.
    bearing = math.atan2(0.5, 2.0 - LENS_OFFSET)
    assert len(see(world, 0.0, 0.0, bearing - FIELD_OF_VIEW / 2 - 0.05)) == 1


def test_corner_landmarks_are_visible_although_walls_meet_at_their_axis():
    world = load_world('task1')
    colours = {tuple(o.colors) for o in see(world, 0.0, 0.0, math.pi / 4)}
    assert colours == {(1.0, 0.0, 0.0)}                               # NE red
    colours = {tuple(o.colors) for o in see(world, 0.0, 0.0, -3 * math.pi / 4)}
    assert colours == {(0.0, 1.0, 0.0)}                               # SW green
