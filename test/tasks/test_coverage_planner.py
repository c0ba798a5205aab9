import pytest

from lab4.maze.world import Wall, World, load_world
from lab4.tasks.coverage_planner import count_revisits, direction_between, plan_coverage


def box(cols, rows):
    return World([Wall(0, 0, cols, 0, 0.012), Wall(cols, 0, cols, rows, 0.012),
                  Wall(cols, rows, 0, rows, 0.012), Wall(0, rows, 0, 0, 0.012)])


def assert_valid_walk(world, walk, start):
    assert walk[0] == start
    assert set(walk) == set(range(1, world.n_cells + 1))
    for a, b in zip(walk, walk[1:]):
        assert not world.has_wall(a, direction_between(world, a, b))


@pytest.mark.parametrize('cols,rows', [(5, 5), (7, 3)])
def test_covers_every_cell_once_from_the_corners(cols, rows):
    world = box(cols, rows)
    for start in (1, cols, world.n_cells - cols + 1, world.n_cells):
        walk = plan_coverage(world, start)
        assert_valid_walk(world, walk, start)
        assert count_revisits(walk) == 0
        assert len(walk) == world.n_cells


def test_corner_start_is_a_lawnmower_along_the_longer_side():
    walk = plan_coverage(box(7, 3), 1)
    assert walk == [1, 2, 3, 4, 5, 6, 7, 14, 13, 12, 11, 10, 9, 8, 15, 16, 17, 18, 19, 20, 21]
    walk = plan_coverage(box(3, 7), 1)
    assert walk[:8] == [1, 4, 7, 10, 13, 16, 19, 20]


@pytest.mark.parametrize('cols,rows', [(5, 5), (7, 3)])
def test_every_start_needs_at_most_the_parity_minimum(cols, rows):
    world = box(cols, rows)
    for start in range(1, world.n_cells + 1):
        walk = plan_coverage(world, start)
        assert_valid_walk(world, walk, start)
        # In an odd-sized grid a start of the minority colour cannot avoid one revisit.
        row, col = divmod(start - 1, cols)
        minority = world.n_cells % 2 == 1 and (row + col) % 2 == 1
        assert count_revisits(walk) == (1 if minority else 0)


def test_respects_walls_and_skips_visited():
    maze = load_world('task2')
    walk = plan_coverage(maze, 7)
    assert_valid_walk(maze, walk, 7)
    rest = plan_coverage(load_world('task1'), 13, visited=[1, 2, 3, 4, 5])
    assert set(rest) == set(range(6, 26)) and rest[0] == 13


def test_corridor_from_the_middle_goes_to_one_end_and_back():
    walk = plan_coverage(box(7, 1), 3)
    assert walk == [3, 2, 1, 2, 3, 4, 5, 6, 7]


def test_direction_between():
    world = box(5, 5)
    assert direction_between(world, 7, 8) == 'E' and direction_between(world, 7, 2) == 'N'
    with pytest.raises(ValueError):
        direction_between(world, 7, 9)
