import math

import numpy as np
import pytest

from lab4.localization.grid import Grid, GridError


def test_default_shape_and_centres():
    g = Grid()
    assert (g.nx, g.ny, g.nk) == (100, 80, 36)
    assert g.shape == (100, 80, 36) and g.size == 288000
    assert g.xs[0] == pytest.approx(0.05) and g.xs[-1] == pytest.approx(9.95)
    assert g.thetas[9] == pytest.approx(math.radians(90))


def test_extent_spans_the_cells():
    # 1.05 m of 0.1 m cells rounds to 10 cells: the extent is where the cells end, not 1.05.
    g = Grid(0.0, 1.05, -1.0, 1.0, cell=0.1)
    assert g.extent == (g.x_min, g.x_max, g.y_min, g.y_max)
    x_min, x_max, y_min, y_max = g.extent
    assert (x_max - x_min, y_max - y_min) == pytest.approx((g.nx * g.cell, g.ny * g.cell))
    assert x_max == pytest.approx(1.0) and (x_min, y_min) == (0.0, -1.0)


def test_start_cell_is_17_2_10_one_based():
    g = Grid()
    index = g.index(1.65, 0.15, math.radians(90))
    assert tuple(int(v) for v in index) == (16, 1, 9)
    assert tuple(int(v) for v in g.one_based(*index)) == (17, 2, 10)
    x, y, theta = g.pose(*g.zero_based(17, 2, 10))
    assert (x, y, theta) == pytest.approx((1.65, 0.15, math.radians(90)))


def test_round_trip_vectorised():
    g = Grid(cell=0.05, heading_bins=72)
    i, j, k = np.meshgrid(np.arange(g.nx), np.arange(g.ny), np.arange(g.nk), indexing='ij')
    back = g.index(*g.pose(i, j, k))
    for a, b in zip(back, (i, j, k)):
        assert np.array_equal(a, b)
    one = g.one_based(i, j, k)
    assert all(np.array_equal(a, b) for a, b in zip(g.zero_based(*one), (i, j, k)))


def test_heading_bins_are_centred_and_wrap():
    g = Grid()
    assert g.heading_bin(math.radians(4.9)) == 0
    assert g.heading_bin(math.radians(5.1)) == 1
    assert g.heading_bin(math.radians(-4.9)) == 0
    assert g.heading_bin(math.radians(355.1)) == 0
    assert g.heading_bin(math.radians(-90)) == 27


def test_outside_the_grid():
    g = Grid()
    assert not g.contains(10.0, 1.0) and not g.contains(-0.01, 1.0) and g.contains(9.99, 7.99)
    with pytest.raises(GridError, match='outside'):
        g.index(1.0, 8.5, 0.0)
    assert tuple(int(v) for v in g.clipped_index(12.0, -3.0, 0.0)) == (99, 0, 0)


@pytest.mark.parametrize('kwargs', [dict(cell=0), dict(x_max=-1.0), dict(heading_bins=0),
                                    dict(heading_bins=2.5), dict(cell=float('nan')),
                                    dict(cell=20.0)])
def test_bad_grids(kwargs):
    with pytest.raises(GridError):
        Grid(**kwargs)
