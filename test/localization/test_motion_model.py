import math

import numpy as np
import pytest

from lab4.localization.belief import COVARIANCE, FULL, MT, Belief
from lab4.localization.grid import Grid
from lab4.localization.motion_model import MotionModel
from scene import moments


@pytest.fixture
def grid():
    return Grid()


def point(grid, x, y, theta, sigma_theta=0.0):
    """A belief of one state at world pose (x, y, theta), no position spread."""
    return Belief.gaussian(grid, (x, y, theta), 0.0, sigma_theta)


def drive(model, belief, dx, dy, dtheta=0.0):
    model.translate(belief, dx, dy)
    model.rotate(belief, dtheta, math.hypot(dx, dy))
    belief.bucket()


@pytest.mark.parametrize('heading, dx, dy, want', [
    (90, 0.3, 0.0, (1.65, 0.45)),    # facing +y: 0.3 m forward is up
    (0, 0.3, 0.0, (1.95, 0.15)),     # facing +x
    (180, 0.2, 0.0, (1.45, 0.15)),   # facing -x
    (90, 0.0, 0.2, (1.45, 0.15)),    # facing +y, 0.2 m to the robot's left is -x
    (0, 0.0, 0.2, (1.65, 0.35)),     # facing +x, 0.2 m to the left is +y
    (-90, 0.0, 0.2, (1.85, 0.15)),   # facing -y, 0.2 m to the left is +x
])
def test_pure_translation_moves_the_mean_exactly(grid, heading, dx, dy, want):
    model = MotionModel(0.0, drift_noise=0.0)
    b = point(grid, 1.65, 0.15, math.radians(heading))
    drive(model, b, dx, dy)
    total, mean, cov = moments(b)
    assert mean[:2] == pytest.approx(want, abs=1e-12)
    assert total == pytest.approx(1.0) and b.size == 1
    assert np.abs(cov).max() < 1e-20
    # The state is filed under the cell holding its mean.
    assert tuple(b.index[:2, 0]) == tuple(int(v) for v in grid.index(*want, 0.0)[:2])


def test_each_state_moves_along_its_own_heading(grid):
    # Bin 0 is centred on 90 degrees; the state's heading is 30 degrees off it: 1 m forward is
    # (cos 120, sin 120) m.
    model = MotionModel(0.0, drift_noise=0.0)
    b = point(grid, 5.05, 4.05, math.radians(90))
    b.fields[MT] = math.radians(30.0)
    drive(model, b, 1.0, 0.0)
    assert moments(b)[1][:2] == pytest.approx(
        (5.05 + math.cos(math.radians(120)), 4.05 + math.sin(math.radians(120))), abs=1e-12)


def test_turning_is_exact_and_moves_no_probability_between_bins(grid):
    model = MotionModel(rotation_noise=math.radians(2.0), drift_noise=0.0)
    b = point(grid, 1.65, 0.15, math.radians(90), math.radians(1.0))
    before = b.dense()
    model.rotate(b, math.radians(23.0))
    assert np.array_equal(b.dense(), before)
    assert math.degrees(b.headings()[0]) == pytest.approx(113.0)
    expected = math.radians(1.0) ** 2 + model.rotation_variance(math.radians(23.0))
    assert b.fields[COVARIANCE][FULL[2][2], 0] == pytest.approx(expected)


@pytest.mark.parametrize('heading', [0, 30, 45, 90, 137])
def test_driving_adds_exactly_the_modelled_spread(grid, heading):
    # Issue 12's diagnostic: one state driven 2 m in 6 cm steps, no measurement. The histogram
    # this filter replaced spread it 1.6 times as much along the motion as the noise does (its
    # resampling's f (1 - f) cells^2); here the belief's covariance is the model's, exactly, and
    # its mean is where the odometry says, whatever the heading and however the cells are cut.
    model = MotionModel(translation_noise=0.05, drift_noise=0.0)
    theta = math.radians(heading)
    b = point(grid, 4.03, 3.97, theta)
    for _ in range(33):
        drive(model, b, 0.06, 0.0)
    total, mean, cov = moments(b)
    assert total == pytest.approx(1.0, abs=1e-12)
    assert mean[:2] == pytest.approx((4.03 + 1.98 * math.cos(theta), 3.97 + 1.98 * math.sin(theta)),
                                     abs=1e-9)
    expected = model.translation_variance(0.06) * 33
    assert cov[:2, :2] == pytest.approx(np.eye(2) * expected, rel=1e-9, abs=1e-12)
    assert b.size > 1   # 0.33 m of spread: a histogram over cells, not one state


def test_a_heading_spread_turns_into_a_spread_across_the_motion(grid):
    # No translation noise: a heading of standard deviation tau driven d sideways-spreads by
    # d tau (the motion's Jacobian), correlated with the heading.
    model = MotionModel(translation_noise=0.0, drift_noise=0.0)
    tau = math.radians(2.0)
    b = point(grid, 2.05, 2.05, 0.0, tau)
    drive(model, b, 0.5, 0.0)
    _, mean, cov = moments(b)
    assert cov[1, 1] == pytest.approx(0.25 * tau * tau, rel=1e-9)
    assert cov[0, 0] == pytest.approx(0.0, abs=1e-18)
    assert cov[1, 2] == pytest.approx(0.5 * tau * tau, rel=1e-9)


def test_what_is_pushed_past_the_grid_edge_leaves_it(grid):
    # No wall: belief pushed past the last column is dropped (the filter renormalises and keeps
    # a margin beyond the reported area); none of it piles up in the edge cells.
    model = MotionModel(0.0, drift_noise=0.0)
    b = point(grid, 9.85, 4.05, 0.0)
    drive(model, b, 0.5, 0.0)
    assert b.size == 0 and b.total() == 0.0
    b = point(grid, 9.85, 4.05, 0.0)
    drive(model, b, 0.1, 0.0)
    assert b.total() == pytest.approx(1.0) and b.index[0, 0] == 99


def test_driving_widens_the_heading(grid):
    model = MotionModel(drift_noise=math.radians(3.0))
    still, driven = point(grid, 1.65, 0.15, 1.0), point(grid, 1.65, 0.15, 1.0)
    model.rotate(still, 0.0, distance=0.0)
    model.rotate(driven, 0.0, distance=1.0)
    assert still.fields[COVARIANCE][FULL[2][2], 0] == 0.0
    assert driven.fields[COVARIANCE][FULL[2][2], 0] == pytest.approx(
        math.radians(3.0) ** 2 * 10, rel=1e-9)


def test_states_that_meet_in_a_cell_merge_with_their_moments(grid):
    # Two states 0.06 m apart along x, both facing +x, the rear one at a heading 4 degrees off:
    # 0.06 m forward files both under one cell, as one state holding both and their mixture's
    # mean and covariance.
    model = MotionModel(0.0, drift_noise=0.0)
    b = point(grid, 5.02, 4.05, 0.0)
    rear = point(grid, 4.96, 4.05, 0.0)
    rear.fields[MT] = math.radians(-4.0)
    b.add(rear.index, rear.fields)
    b.fields[0] = (0.75, 0.25)
    model.translate(b, 0.06, 0.0)
    before = moments(b)
    b.bucket()
    assert b.size == 1
    after = moments(b)
    assert after[1] == pytest.approx(before[1], abs=1e-12)
    assert after[2] == pytest.approx(before[2], abs=1e-12)
    assert math.degrees(after[1][2]) == pytest.approx(-1.0)
