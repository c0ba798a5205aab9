import math

import numpy as np
import pytest

from lab4.localization.belief import Belief
from lab4.localization.grid import Grid
from lab4.localization.motion_model import MotionModel, passes_needed, tap_weights


@pytest.fixture
def grid():
    return Grid()


def point_mass(grid, i, j, k, mu=0.0, var=0.0):
    """A belief holding everything in state (i, j, k), heading offset mu, variance var, in a box
    of every heading bin."""
    excess = np.zeros((1, 1, grid.nk), dtype=np.float32)
    excess[0, 0, k] = 1.0
    belief = Belief(grid, excess, (i, j), 0, var)
    belief.mu[0, 0, k] = mu
    return belief


def peak(belief):
    return belief.argmax()[0]


def mean_cell(belief, axis):
    dense = belief.dense()
    other = tuple(a for a in range(3) if a != axis)
    w = dense.sum(axis=other, dtype=np.float64)
    return float(np.dot(w, np.arange(len(w))) / w.sum())


def test_tap_weights_moments():
    for shift in (-0.7, -0.2, 0.0, 0.3, 0.5):
        for variance in (0.0, 0.1, 0.3):
            wm, w0, wp = tap_weights(shift, variance)
            assert wm + w0 + wp == pytest.approx(1.0)
            assert min(wm, w0, wp) >= -1e-12
            assert wp - wm == pytest.approx(shift)
            # Never narrower than linear interpolation.
            assert wp + wm - shift ** 2 >= abs(shift) * (1 - abs(shift)) - 1e-12


def test_passes_needed():
    assert passes_needed(0.5, 0.2) == 1
    assert passes_needed(1.0, 0.2) == 2
    assert passes_needed(3.2, 0.0) == 4
    assert passes_needed(0.0, 0.9) == 2   # one pass would put more weight beside than on centre
    for shift, variance in ((0.0, 0.9), (0.3, 2.0), (0.9, 0.1)):
        n = passes_needed(shift, variance)
        wm, w0, wp = tap_weights(shift / n, variance / n)
        assert w0 >= min(wm, wp) - 1e-12


@pytest.mark.parametrize('k, dx, dy, want', [
    (9, 0.3, 0.0, (16, 4, 9)),    # facing +y: 0.3 m forward is 3 cells up
    (0, 0.3, 0.0, (19, 1, 0)),    # facing +x: 3 cells right
    (18, 0.2, 0.0, (14, 1, 18)),  # facing -x: 2 cells left
    (9, 0.0, 0.2, (14, 1, 9)),    # facing +y, 0.2 m to the robot's left is -x
    (0, 0.0, 0.2, (16, 3, 0)),    # facing +x, 0.2 m to the left is +y
    (27, 0.0, 0.2, (18, 1, 27)),  # facing -y, 0.2 m to the left is +x
])
def test_pure_translation_moves_point_mass(grid, k, dx, dy, want):
    model = MotionModel(grid, 0.0)
    belief = point_mass(grid, 16, 1, k)
    model.translate(belief, dx, dy)
    assert peak(belief) == want
    assert belief.argmax()[1] == pytest.approx(1.0, abs=1e-5)


def test_each_state_moves_along_its_own_heading(grid):
    # Bin 9 is centred on 90 degrees; the state's heading is 90 + 30 degrees: 1 m forward is
    # (cos 120, sin 120) m, not straight up.
    model = MotionModel(grid, 0.0)
    belief = point_mass(grid, 50, 20, 9, mu=math.radians(30.0))
    model.translate(belief, 1.0, 0.0)
    assert mean_cell(belief, 0) == pytest.approx(50 + 10 * math.cos(math.radians(120)), abs=1e-3)
    assert mean_cell(belief, 1) == pytest.approx(20 + 10 * math.sin(math.radians(120)), abs=1e-3)


def test_turning_is_exact_and_moves_no_probability_between_bins(grid):
    model = MotionModel(grid, rotation_noise=math.radians(2.0), drift_noise=0.0)
    belief = point_mass(grid, 16, 1, 9, var=math.radians(1.0) ** 2)
    before = belief.dense()
    model.rotate(belief, math.radians(23.0))
    assert np.array_equal(belief.dense(), before)
    # Bin 9 is now centred on 9 x 10 + 23 degrees: the state's heading is exactly that.
    assert math.degrees(belief.thetas[9] + belief.mu[0, 0, 9]) == pytest.approx(113.0)
    expected = math.radians(1.0) ** 2 + model.rotation_variance(math.radians(23.0))
    assert float(belief.var[0, 0, 9]) == pytest.approx(expected, rel=1e-5)


def test_sub_cell_motion_is_not_lost(grid):
    model = MotionModel(grid, 0.0)
    belief = point_mass(grid, 50, 40, 0)
    for _ in range(10):
        model.translate(belief, 0.03, 0.0)   # 10 x 0.3 cells
    assert mean_cell(belief, 0) == pytest.approx(53.0, abs=1e-3)
    assert peak(belief)[0] == 53


def test_noise_spreads_with_motion(grid):
    model = MotionModel(grid)
    short, long = point_mass(grid, 50, 40, 0), point_mass(grid, 50, 40, 0)
    model.translate(short, 0.05, 0.0)
    model.translate(long, 0.5, 0.0)
    assert long.argmax()[1] < short.argmax()[1] < 1.0


def test_motion_preserves_total_probability_inside_the_grid(grid):
    model = MotionModel(grid)
    rng = np.random.default_rng(3)
    excess = rng.random((20, 20, grid.nk)).astype(np.float32)
    belief = Belief(grid, excess / excess.sum(), (40, 30), 0, 0.01)
    for dx, dy, dtheta in [(0.05, 0.01, 0.0), (0.0, 0.0, 0.3), (0.6, -0.4, -1.2), (1.0, 0.0, 3.0)]:
        model.translate(belief, dx, dy)
        model.rotate(belief, dtheta)
        assert belief.total() == pytest.approx(1.0, abs=1e-5)
        assert belief.excess.min() >= 0.0 and belief.var.min() >= 0.0


def test_what_is_pushed_past_the_grid_edge_leaves_it(grid):
    # No wall: belief pushed past the last column is dropped (the filter renormalises and keeps
    # a margin beyond the reported area), none of it piles up in the edge cells.
    model = MotionModel(grid, 0.0)
    belief = point_mass(grid, 98, 40, 0)
    model.translate(belief, 0.5, 0.0)
    assert belief.total() == pytest.approx(0.0, abs=1e-6)
    belief = point_mass(grid, 97, 40, 0)
    model.translate(belief, 0.05, 0.0)   # 97.5: half in 97, half in 98, none lost
    assert belief.total() == pytest.approx(1.0, abs=1e-6)
    assert belief.dense()[98, 40, 0] == pytest.approx(0.5, abs=1e-6)
    # From 98, 1.5 cells in two passes of 0.75: 0.0625 stays in 98, 0.375 ends in 99 and the
    # rest, past 99, is gone.
    belief = point_mass(grid, 98, 40, 0)
    model.translate(belief, 0.15, 0.0)
    assert belief.total() == pytest.approx(0.4375, abs=1e-6)
    assert belief.dense()[99, 40, 0] == pytest.approx(0.375, abs=1e-6)


def test_y_shift_does_not_leak_between_x_rows(grid):
    model = MotionModel(grid, 0.0)
    belief = point_mass(grid, 10, 79, 9)
    model.translate(belief, 0.1, 0.0)   # +y at the top edge: leaves the grid
    dense = belief.dense()
    assert dense[11, 0, 9] == 0.0 and dense.sum() == pytest.approx(0.0, abs=1e-6)
    belief = point_mass(grid, 10, 0, 27)
    model.translate(belief, 0.1, 0.0)   # -y at the bottom edge
    assert belief.dense()[9, 79, 27] == 0.0


def test_driving_widens_the_heading(grid):
    model = MotionModel(grid, drift_noise=math.radians(3.0))
    still, driven = point_mass(grid, 16, 1, 9), point_mass(grid, 16, 1, 9)
    model.rotate(still, 0.0, distance=0.0)
    model.rotate(driven, 0.0, distance=1.0)
    assert float(still.var[0, 0, 9]) == 0.0
    assert float(driven.var[0, 0, 9]) == pytest.approx(math.radians(3.0) ** 2 * 10, rel=1e-5)


def test_merged_states_keep_the_moment_matched_heading(grid):
    # Two states facing about +x in cells 50 and 51, headings +2 and -4 degrees off the bin's
    # centre. Half a cell forward splits each in two: cell 51 gets half of each, and its state
    # is their mixture: mean heading (0.375 x 2 + 0.125 x -4) / 0.5 = 0.5 degrees, variance
    # (0.375 x 4 + 0.125 x 16) / 0.5 - 0.25 = 6.75 deg^2; the y pass then moves the merged
    # state by its own heading: 0.5 sin(0.5 deg) of a cell up.
    model = MotionModel(grid, 0.0)
    excess = np.zeros((2, 1, grid.nk), dtype=np.float32)
    excess[:, 0, 0] = (0.75, 0.25)
    belief = Belief(grid, excess, (50, 40), 0, 0.0)
    belief.mu[:, 0, 0] = (math.radians(2.0), math.radians(-4.0))
    model.translate(belief, 0.05, 0.0)
    kept = 0.5 * (1.0 - 0.5 * math.sin(math.radians(0.5)))
    assert belief.dense()[51, 40, 0] == pytest.approx(kept, abs=2e-4)
    here = (51 - belief.i0, 40 - belief.j0, 0)
    assert math.degrees(float(belief.mu[here])) == pytest.approx(0.5, abs=0.02)
    assert math.degrees(math.degrees(float(belief.var[here]))) == pytest.approx(6.75, abs=0.05)
