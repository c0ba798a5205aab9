import math

import numpy as np
import pytest

from lab4.localization.belief import REBIN, Belief
from lab4.localization.grid import Grid


@pytest.fixture
def grid():
    return Grid(0.0, 2.0, 0.0, 1.0, cell=0.1, heading_bins=12)


def random_belief(grid, origin=(5, 3), shape=(6, 4, 12), k0=0, seed=0):
    rng = np.random.default_rng(seed)
    excess = rng.random(shape).astype(np.float32)
    belief = Belief(grid, excess / excess.sum(), origin, k0, 0.01)
    belief.mu[...] = rng.uniform(-0.2, 0.2, shape)
    return belief


def test_pad_and_expand_keep_the_belief(grid):
    b = random_belief(grid)
    dense = b.dense()
    b.pad(2, 1, 2)
    assert b.excess.shape == (10, 6, 12) and np.array_equal(b.dense(), dense)
    b.expand()
    assert b.full and np.array_equal(b.dense(), dense)
    assert float(b.var[0, 0, 0]) == pytest.approx(0.01)   # padding carries floor_variance


def test_crop_keeps_what_is_above_the_threshold_and_a_margin(grid):
    excess = np.zeros(grid.shape, dtype=np.float32)
    excess[8, 5, 3] = 1.0
    excess[9, 5, 4] = 1e-3
    excess[15, 9, 7] = 1e-8      # below 1e-6 of the peak: cropped away
    b = Belief(grid, excess, (0, 0), 0, 0.0)
    b.crop(1e-6, margin=1)
    assert b.window == (7, 11, 4, 7)
    assert list(b.bins) == [3, 4]
    assert float(b.total()) == pytest.approx(1.001, rel=1e-6)
    b.crop(0.0)   # threshold 0: the dense filter, nothing changes
    assert b.window == (7, 11, 4, 7)


def test_crop_of_a_full_circle_of_bins_may_wrap(grid):
    excess = np.zeros(grid.shape, dtype=np.float32)
    excess[8, 5, [11, 0, 1]] = (0.3, 0.4, 0.3)
    b = Belief(grid, excess, (0, 0), 0, 0.0)
    dense = b.dense()
    b.crop(1e-6)
    assert list(b.bins) == [11, 0, 1] and b.k0 == 11
    assert np.array_equal(b.dense(), dense)
    # Its headings follow the bins: bin 11 is centred on 330 degrees.
    assert math.degrees(b.thetas[0]) == pytest.approx(330.0)


def test_rebin_moves_a_state_to_the_next_bin_and_merges_moments(grid):
    excess = np.zeros((1, 1, 2), dtype=np.float32)
    excess[0, 0] = (0.6, 0.4)
    b = Belief(grid, excess, (4, 4), 5, 0.0)
    w = grid.bin_width
    # Bin 5's state has drifted past REBIN bins up; bin 6's sits at its centre.
    b.mu[0, 0, 0] = (REBIN + 0.05) * w
    b.var[0, 0, 0] = 0.001
    b.rebin()
    dense = b.dense()
    assert dense[4, 4, 5] == pytest.approx(0.0) and dense[4, 4, 6] == pytest.approx(1.0)
    here = (0, 0, list(b.bins).index(6))
    offset = (REBIN + 0.05 - 1.0) * w
    assert float(b.mu[here]) == pytest.approx(0.6 * offset, rel=1e-4)
    spread = 0.6 * (0.001 + offset ** 2) - (0.6 * offset) ** 2
    assert float(b.var[here]) == pytest.approx(spread, rel=1e-3)


def test_xy_is_the_heading_sum_on_a_window_of_cells(grid):
    b = random_belief(grid)
    b.floor = 1e-4
    xy = b.xy(4, 2, 8, 6)
    dense = b.dense().sum(axis=2)
    assert xy == pytest.approx(dense[4:12, 2:8], rel=1e-5)


def test_argmax_and_around_in_grid_indices(grid):
    b = random_belief(grid, origin=(3, 2), k0=4)
    (i, j, k), p = b.argmax()
    assert b.dense()[i, j, k] == pytest.approx(p)
    values, headings, (i0, i1), (j0, j1) = b.around(i, j, k)
    assert values.shape == (i1 - i0, j1 - j0, 3)
    assert values[i - i0, j - j0, 1] == pytest.approx(p)
    m = (k - b.k0) % grid.nk
    assert headings[i - i0, j - j0, 1] == pytest.approx(b.thetas[m] + b.mu[i - 3, j - 2, m])
