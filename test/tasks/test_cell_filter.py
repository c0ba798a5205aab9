import numpy as np
import pytest

from lab4.maze.world import load_fairis_xml
from lab4.tasks.cell_filter import CellFilter, best_cells, entropy_bits, move_targets
from lab4.tasks.wall_model import WallSensorModel
from ring_maze import ring_maze


@pytest.fixture
def maze8(course_file):
    return load_fairis_xml(course_file('fairis', 'maze8.xml'))


def one_hot(world, cell):
    p = np.zeros(world.n_cells)
    p[cell - 1] = 1.0
    return p


def test_prediction_moves_mass_to_the_neighbour_in_the_moved_direction(maze8):
    f = CellFilter(maze8, p_move=0.9)
    f.belief = one_hot(maze8, 12)
    f.predict('E')
    assert f.belief[13 - 1] == pytest.approx(0.9)
    assert f.belief[12 - 1] == pytest.approx(0.1)
    assert f.belief.sum() == pytest.approx(1.0)


def test_prediction_respects_walls(maze8):
    f = CellFilter(maze8, p_move=0.9)
    f.belief = 0.5 * one_hot(maze8, 12) + 0.5 * one_hot(maze8, 7)
    f.predict('N')      # 12 has a wall north (0101), 7 too (1101): nothing may move
    assert np.allclose(f.belief, 0.5 * one_hot(maze8, 12) + 0.5 * one_hot(maze8, 7))
    f.predict('S')      # 12 south is walled too; 7 south is walled (1101)
    assert np.allclose(f.belief, 0.5 * one_hot(maze8, 12) + 0.5 * one_hot(maze8, 7))
    f.predict('E')      # 12 -> 13 and 7 -> 8 are open
    assert f.belief[13 - 1] == pytest.approx(0.45) and f.belief[8 - 1] == pytest.approx(0.45)


def test_a_move_reported_done_weighs_cells_walled_that_way_by_a_failed_move(maze8):
    f = CellFilter(maze8, p_move=0.9)
    f.belief = 0.5 * one_hot(maze8, 11) + 0.5 * one_hot(maze8, 12)
    f.predict('N')      # 11 (1000) is open north, 12 (0101) is walled: only a move that failed leaves it there
    total = 0.5 * 0.9 + 0.5 * 0.1 + 0.5 * 0.1
    assert f.belief[6 - 1] == pytest.approx(0.45 / total)
    assert f.belief[11 - 1] == pytest.approx(0.05 / total) and f.belief[12 - 1] == pytest.approx(0.05 / total)
    assert f.belief.sum() == pytest.approx(1.0)


def test_a_certain_move_keeps_the_belief_when_every_cell_is_walled_that_way(maze8):
    f = CellFilter(maze8, p_move=1.0)
    f.belief = 0.5 * one_hot(maze8, 12) + 0.5 * one_hot(maze8, 7)
    f.predict('N')      # both walled north: no hypothesis allows the move, the robot stayed
    assert np.allclose(f.belief, 0.5 * one_hot(maze8, 12) + 0.5 * one_hot(maze8, 7))
    f.predict('E')
    assert np.allclose(f.belief, 0.5 * one_hot(maze8, 13) + 0.5 * one_hot(maze8, 8))


def test_along_a_corridor_failed_moves_do_not_outgrow_the_true_walk():
    # The ring maze's top row is a 17-cell corridor: from its corner (1100) every cell reads 0101,
    # so only the motion model tells "moved k" from "moved k - 1"; with a failed move as likely as
    # the course's 0.1 the k - 1 hypotheses (k of them) outweigh the true one after about 10 moves.
    world = ring_maze()
    model, f = WallSensorModel(), CellFilter(world)
    f.update(model.likelihood(world.wall_table, [1, 1, 0, 0]))
    for k in range(1, 15):
        f.predict('E')
        f.update(model.likelihood(world.wall_table, [0, 1, 0, 1]))
        assert 1 + k in f.best_cells()
    assert f.best_cells() == [15]


def test_arena_edge_keeps_the_mass(maze8):
    targets = move_targets(maze8)
    assert targets['W'][1 - 1] == 1 - 1 and targets['N'][3 - 1] == 3 - 1
    assert targets['S'][6 - 1] == 11 - 1 and targets['N'][6 - 1] == 1 - 1
    # Every move target agrees with World.neighbour wherever the wall table allows the move.
    for d, t in targets.items():
        for c in range(1, 26):
            expected = maze8.neighbour(c, d) if not maze8.has_wall(c, d) else c
            assert t[c - 1] + 1 == (expected or c)


def test_update_multiplies_and_normalises(maze8):
    f = CellFilter(maze8)
    like = np.ones(25)
    like[3 - 1] = 4.0
    f.update(like)
    assert f.belief[3 - 1] == pytest.approx(4.0 / 28.0)
    assert f.best_cells() == [3]
    assert f.peak() == pytest.approx(4.0 / 28.0)


def test_update_weighs_the_measurement_by_the_prior(maze8):
    f = CellFilter(maze8)
    f.belief = 0.8 * one_hot(maze8, 1) + 0.2 * one_hot(maze8, 2)
    like = np.ones(25)
    like[2 - 1] = 3.0
    f.update(like)
    assert f.belief[1 - 1] == pytest.approx(0.8 / 1.4) and f.belief[2 - 1] == pytest.approx(0.6 / 1.4)
    assert f.best_cells() == [1]


def test_update_contradicting_the_belief_restarts_from_the_measurement(maze8):
    f = CellFilter(maze8)
    f.belief = one_hot(maze8, 1)
    f.update(one_hot(maze8, 2) * 0.3)
    assert f.best_cells() == [2] and f.peak() == pytest.approx(1.0)


def test_ties_and_entropy():
    assert best_cells([0.25, 0.25, 0.25 + 1e-13, 0.0]) == [1, 2, 3]
    assert best_cells([0.3, 0.3, 0.2, 0.2]) == [1, 2]
    assert entropy_bits([0.25] * 4) == pytest.approx(2.0)
    assert entropy_bits([1.0, 0.0]) == 0.0
