import math

import numpy as np
import pytest

from lab4.localization.grid import Grid
from lab4.localization.motion_model import MotionModel, passes_needed, tap_weights


def point_mass(grid, i, j, k):
    belief = np.zeros(grid.shape, dtype=np.float32)
    belief[i, j, k] = 1.0
    return belief


def peak(belief):
    return tuple(int(v) for v in np.unravel_index(belief.argmax(), belief.shape))


def mean_cell(belief, axis):
    other = tuple(a for a in range(3) if a != axis)
    w = belief.sum(axis=other)
    return float(np.dot(w, np.arange(len(w))) / w.sum())


@pytest.fixture
def grid():
    return Grid()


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
    model = MotionModel(grid, translation_noise=0.0)
    belief = model.translate(point_mass(grid, 16, 1, k), dx, dy)
    assert peak(belief) == want
    assert belief.max() == pytest.approx(1.0, abs=1e-5)


@pytest.mark.parametrize('k, dtheta, want', [(9, math.radians(30), 12), (9, math.radians(-90), 0),
                                              (35, math.radians(20), 1)])
def test_pure_rotation_moves_point_mass_to_bin(grid, k, dtheta, want):
    model = MotionModel(grid, rotation_noise=0.0)
    belief = model.rotate(point_mass(grid, 16, 1, k), dtheta)
    assert peak(belief) == (16, 1, want)
    assert belief.max() == pytest.approx(1.0, abs=1e-5)


def test_sub_cell_motion_is_not_lost(grid):
    model = MotionModel(grid, translation_noise=0.0)
    belief = point_mass(grid, 50, 40, 0)
    for _ in range(10):
        belief = model.translate(belief, 0.03, 0.0)   # 10 x 0.3 cells
    assert mean_cell(belief, 0) == pytest.approx(53.0, abs=1e-3)
    assert peak(belief)[0] == 53


def test_noise_spreads_with_motion(grid):
    model = MotionModel(grid)
    short = model.translate(point_mass(grid, 50, 40, 0), 0.05, 0.0)
    long = model.translate(point_mass(grid, 50, 40, 0), 0.5, 0.0)
    assert long.max() < short.max() < 1.0


def test_motion_preserves_total_probability(grid):
    model = MotionModel(grid)
    rng = np.random.default_rng(3)
    belief = rng.random(grid.shape).astype(np.float32)
    belief /= belief.sum()
    for dx, dy, dtheta in [(0.05, 0.01, 0.0), (0.0, 0.0, 0.3), (0.6, -0.4, -1.2), (2.0, 0.0, 3.0)]:
        belief = model.rotate(model.translate(belief, dx, dy), dtheta)
        assert float(belief.sum(dtype=np.float64)) == pytest.approx(1.0, abs=1e-5)
        assert belief.min() >= 0.0


def test_border_is_a_wall(grid):
    model = MotionModel(grid, translation_noise=0.0)
    belief = model.translate(point_mass(grid, 98, 40, 0), 0.5, 0.0)
    assert peak(belief) == (99, 40, 0)
    assert float(belief.sum()) == pytest.approx(1.0, abs=1e-6)
    belief = model.translate(point_mass(grid, 3, 1, 27), 0.4, 0.0)   # facing -y at the bottom
    assert peak(belief) == (3, 0, 27)
    assert float(belief.sum()) == pytest.approx(1.0, abs=1e-6)


def test_y_shift_does_not_leak_between_x_rows(grid):
    model = MotionModel(grid, translation_noise=0.0)
    belief = model.translate(point_mass(grid, 10, 79, 9), 0.1, 0.0)   # +y at the top edge
    assert belief[10, 79, 9] == pytest.approx(1.0, abs=1e-6)
    assert belief[11, 0, 9] == 0.0
    belief = model.translate(point_mass(grid, 10, 0, 27), 0.1, 0.0)   # -y at the bottom edge
    assert belief[10, 0, 27] == pytest.approx(1.0, abs=1e-6)
    assert belief[9, 79, 27] == 0.0


def test_driving_spreads_the_heading(grid):
    model = MotionModel(grid, drift_noise=math.radians(3.0))
    still = model.rotate(point_mass(grid, 16, 1, 9), 0.0, distance=0.0)
    driven = model.rotate(point_mass(grid, 16, 1, 9), 0.0, distance=1.0)
    assert still[16, 1, 9] == pytest.approx(1.0)
    assert peak(driven) == (16, 1, 9) and driven[16, 1, 9] < 0.9
    assert driven[16, 1, 8] == pytest.approx(driven[16, 1, 10]) and driven[16, 1, 8] > 0.05
