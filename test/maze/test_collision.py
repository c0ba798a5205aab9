import math

import pytest

from lab4.maze.collision import ROBOT_RADIUS, Collider, clearance, footprint_overlaps, obstacle_gaps
from lab4.maze.world import load_world


@pytest.fixture
def task1():
    return load_world('task1')


def test_clearance_to_walls_and_cylinders(task1):
    c = Collider(task1)
    assert clearance(0.0, 0.0, c.frames, c.circles) == pytest.approx(2.5 - 0.006)
    # Near the NE landmark: its surface is closer than either wall.
    x = y = 2.0
    assert clearance(x, y, c.frames, c.circles) == pytest.approx(math.hypot(0.5, 0.5) - 0.25)


def test_robot_stops_at_the_wall_and_the_contact_is_counted_once(task1):
    c = Collider(task1)
    x, y = 0.0, 2.2
    for _ in range(20):                      # push north into the wall y=2.5, 3 cm per step
        x, y, blocked = c.move(x, y, x, y + 0.03)
    assert blocked
    assert y <= 2.5 - 0.006 - ROBOT_RADIUS + 1e-12          # never inside the wall
    assert y == pytest.approx(2.5 - 0.006 - ROBOT_RADIUS, abs=1e-4)   # stopped at contact
    assert c.count == 1
    x, y, blocked = c.move(x, y, x, y - 0.03)                # back off: free again
    assert not blocked
    for _ in range(3):
        x, y, _ = c.move(x, y, x, y + 0.05)                  # and hit again: a second contact
    assert c.count == 2


def test_a_fast_step_cannot_tunnel_through_a_wall():
    world = load_world('task2')
    c = Collider(world)
    x, y, blocked = c.move(0.0, 0.0, 0.0, 1.0)               # one huge step across y=0.5
    assert blocked and y < 0.5 - 0.006 - ROBOT_RADIUS + 1e-9 and c.count == 1


def test_cylinder_blocks(task1):
    c = Collider(task1)
    x, y, blocked = c.move(1.8, 1.8, 2.3, 2.3)
    assert blocked and c.count == 1
    assert math.hypot(2.5 - x, 2.5 - y) >= 0.25 + ROBOT_RADIUS - 1e-9


def test_overlapping_robot_may_only_back_out(task1):
    c = Collider(task1)
    y0 = 2.45
    assert c.move(0.0, y0, 0.0, y0 + 0.01)[1] == y0          # deeper: refused
    assert c.move(0.0, y0, 0.0, y0 - 0.01)[1] == y0 - 0.01   # out: allowed


def test_obstacle_gaps_per_wall_and_landmark(task1):
    c = Collider(task1)
    walls, landmarks = obstacle_gaps(2.0, 2.0, c.frames, c.circles)
    assert len(walls) == len(task1.walls) and len(landmarks) == len(task1.landmarks)
    assert min(walls.min(), landmarks.min()) == clearance(2.0, 2.0, c.frames, c.circles)
    ne = [i for i, l in enumerate(task1.landmarks) if (l.x, l.y) == (2.5, 2.5)][0]
    assert landmarks[ne] == pytest.approx(math.hypot(0.5, 0.5) - 0.25)
    assert sorted(walls)[:2] == pytest.approx([0.5 - 0.006, 0.5 - 0.006])   # the N and E walls


def test_footprint_overlaps_names_the_obstacles(task1):
    assert footprint_overlaps(task1, 0.0, 0.0) == ([], [])
    north = [i for i, w in enumerate(task1.walls) if w.y1 == w.y2 == 2.5]
    assert footprint_overlaps(task1, 0.0, 2.4) == (north, [])
    walls, landmarks = footprint_overlaps(task1, 2.3, 2.3)
    assert walls == [] and [task1.landmarks[i][:2] for i in landmarks] == [(2.5, 2.5)]
    # a smaller robot fits where the default one does not
    assert footprint_overlaps(task1, 0.0, 2.4, radius=0.05) == ([], [])


def test_gap_reuses_only_the_last_point_and_an_in_place_turn_stays_put(task1):
    c = Collider(task1)
    assert c.gap(0.0, 0.0) == clearance(0.0, 0.0, c.frames, c.circles)
    assert c.gap(2.0, 2.0) == clearance(2.0, 2.0, c.frames, c.circles)      # not the last point's gap
    assert c.gap(0.0, 0.0) == clearance(0.0, 0.0, c.frames, c.circles)
    assert c.move(0.0, 0.0, 0.0, 0.0) == (0.0, 0.0, False) and c.count == 0
