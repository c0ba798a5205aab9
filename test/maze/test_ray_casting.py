import math

import numpy as np
import pytest

from lab4.maze.generator import generate
from lab4.maze.ray_casting import (FAN_MIN_OBSTACLES, cast_rays, frame_edges, landmark_circles, line_of_sight,
                                   wall_edges, wall_frames)
from lab4.maze.robots import HAMBOT, ROSBOT
from lab4.maze.world import Landmark, Wall, World, load_world

HALF = 0.006        # half the default wall width


@pytest.fixture(scope='module')
def task2():
    return load_world('task2')


def ranges(world, x, y, angles):
    return cast_rays(x, y, angles, wall_edges(world.walls), landmark_circles(world.landmarks))


def test_wall_faces_from_cell_centres(task2):
    # Cell 13 (0, 0): walls north (y=0.5) and south (y=-0.5), open east and west to the boundary.
    west, north, east, south = ranges(task2, 0.0, 0.0, [math.pi, math.pi / 2, 0.0, -math.pi / 2])
    assert north == pytest.approx(0.5 - HALF) and south == pytest.approx(0.5 - HALF)
    assert east == pytest.approx(2.5 - HALF) and west == pytest.approx(2.5 - HALF)
    # Cell 7 (-1, 1), off-centre: west wall x=-1.5, north wall y=1.5, east open to x=2.5.
    w, n, e = ranges(task2, -0.8, 0.9, [math.pi, math.pi / 2, 0.0])
    assert (w, n, e) == pytest.approx((0.7 - HALF, 0.6 - HALF, 3.3 - HALF))


def test_oblique_ray_hits_the_face_at_the_geometric_distance(task2):
    # From (0, 0) at 30 degrees the first face is y = 0.494: distance 0.494 / sin(30 deg).
    d = ranges(task2, 0.0, 0.0, [math.radians(30)])[0]
    assert d == pytest.approx((0.5 - HALF) / math.sin(math.radians(30)))


def test_wall_end_is_hit_through_its_end_face(task2):
    # The wall y=-0.5 ends at x=1.5: a ray along y=-0.5 from the east meets its end face at x=1.506.
    d = ranges(task2, 2.2, -0.5, [math.pi])[0]
    assert d == pytest.approx(2.2 - (1.5 + HALF))


def test_cylinders(course_file):
    world = load_world(course_file('fairis', 'maze7.xml'))
    # From the centre towards the NE corner landmark: distance to centre minus radius.
    d = ranges(world, 0.0, 0.0, [math.pi / 4])[0]
    assert d == pytest.approx(math.hypot(2.5, 2.5) - 0.25)
    # A ray grazing the cylinder off-axis hits at the chord point.
    x, y = 1.0, 2.5 - 0.15               # 0.15 m below the NE centre, looking east
    d = ranges(world, x, y, [0.0])[0]
    assert d == pytest.approx(2.5 - math.sqrt(0.25 ** 2 - 0.15 ** 2) - x)


def test_free_standing_cylinder_and_miss():
    walls = [Wall(-5, -5, 5, -5, 0.012), Wall(5, -5, 5, 5, 0.012), Wall(5, 5, -5, 5, 0.012),
             Wall(-5, 5, -5, -5, 0.012)]
    world = World(walls, [Landmark(2.0, 0.0, 1.0, (1, 0, 0), 0.25)])
    angles = np.array([0.0, math.pi])
    d = ranges(world, 0.0, 0.0, angles)
    assert d == pytest.approx([1.75, 5.0 - HALF])
    assert np.isinf(cast_rays(20.0, 20.0, [0.0], wall_edges(walls), landmark_circles([]))).all()


def test_line_of_sight(task2):
    edges = wall_edges(task2.walls)
    assert line_of_sight(0.0, 0.0, 2.0, 0.0, edges)          # along the open row of cell 13
    assert not line_of_sight(0.0, 0.0, 0.0, 1.0, edges)      # through the wall y=0.5


def test_frame_edges_are_the_wall_edges_and_a_ray_from_inside_a_wall_meets_its_far_side(task2):
    assert np.array_equal(frame_edges(wall_frames(task2.walls)), wall_edges(task2.walls))
    # From inside the wall y=0.5 (0.004 m above its segment) north: its face at y=0.506.
    d = ranges(task2, 0.0, 0.504, [math.pi / 2])[0]
    assert d == pytest.approx(0.506 - 0.504)


@pytest.mark.parametrize('model', [ROSBOT, HAMBOT], ids=lambda m: m.name)
def test_a_lidar_fan_among_many_obstacles_gives_the_same_distances_bit_for_bit(model):
    # A 9 x 9 maze with corner landmarks has well over FAN_MIN_OBSTACLES sides facing a robot:
    # the fan path (each obstacle against its window of rays) runs, and must equal testing every
    # ray against every obstacle, from cell centres, anywhere, on a wall's face, inside a wall and
    # inside a landmark, at lattice and at random headings.
    world = generate(9, seed=4, landmarks='corners', loops=0.3).world()
    edges, circles = wall_edges(world.walls), landmark_circles(world.landmarks)
    facing = (edges[:, 0] * (edges[:, 3] - edges[:, 1]) - edges[:, 1] * (edges[:, 2] - edges[:, 0])) < 0.0
    assert facing.sum() > FAN_MIN_OBSTACLES          # seen from the centre
    rng = np.random.default_rng(7)
    poses = [world.cell_center(c) + (h,) for c in (1, 41, 81) for h in (0.0, math.pi / 2, math.pi)]
    poses += [(x, y, h) for x, y, h in rng.uniform([-4.5, -4.5, -np.pi], [4.5, 4.5, np.pi], (40, 3))]
    e = edges[rng.integers(len(edges), size=10)]
    poses += [(x, y, 1.0) for x, y in 0.5 * (e[:, 0:2] + e[:, 2:4])]                  # on a face
    poses += [(w.x1 + 0.3 * (w.x2 - w.x1), w.y1 + 0.3 * (w.y2 - w.y1), 2.0) for w in world.walls[::7]]
    poses += [(l.x + 0.1, l.y - 0.05, -1.0) for l in world.landmarks]
    for x, y, heading in poses:
        angles = heading + model.lidar_angles
        fan = cast_rays(x, y, angles, edges, circles, step=model.lidar_step)
        every = cast_rays(x, y, angles, edges, circles)
        assert np.array_equal(fan, every), (x, y, heading)
    assert np.isfinite(fan).any()


def test_a_fan_step_that_does_not_fit_the_angles_is_refused(task2):
    with pytest.raises(ValueError, match='no fan'):
        cast_rays(0.0, 0.0, ROSBOT.lidar_angles, wall_edges(task2.walls), landmark_circles([]), step=0.01)
