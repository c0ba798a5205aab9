import math

import numpy as np
import pytest

from lab4.localization.grid import Grid
from lab4.localization.measurement_model import (MAX_RANGE, DetectionModel, MeasurementModel,
                                                 reprojection_residuals, to_frame)

TAGS = {1: (3.0, 2.0, 0.3), 2: (1.0, 5.0, 0.3), 3: (6.0, 6.0, 0.3)}


def seen_from(pose, tag_ids, tags=TAGS):
    """Exact robot-frame detections of `tag_ids` from world `pose`."""
    x, y, theta = pose
    c, s = math.cos(theta), math.sin(theta)
    out = []
    for t in tag_ids:
        dx, dy = tags[t][0] - x, tags[t][1] - y
        out.append((t, c * dx + s * dy, -s * dx + c * dy, 0.0))
    return out


@pytest.fixture(scope='module')
def grid():
    return Grid()


@pytest.fixture(scope='module')
def model(grid):
    return MeasurementModel(grid, TAGS)


def likelihood(model, detections, var=0.0):
    """P(z | state) over the whole grid for states at their bins' centres (mu 0, tau^2 var)."""
    g = model.grid
    zeros = np.zeros(g.shape, dtype=np.float32)
    return model.update(detections, (0, g.nx, 0, g.ny), g.thetas, zeros, zeros + var)


def test_true_pose_beats_wrong_poses(grid, model):
    truth = (2.05, 2.95, math.radians(40))
    out, _, _, used, unknown = likelihood(model, seen_from(truth, [1, 2]))
    assert (used, unknown) == (2, 0)
    i, j, k = (int(v) for v in grid.index(*truth))
    best = out[i, j, k]
    assert best > 0.9
    for wrong in [(i + 3, j, k), (i, j - 4, k), (i, j, (k + 2) % 36), (70, 60, 0)]:
        assert out[wrong] < 0.2 * best
    assert np.unravel_index(out.argmax(), grid.shape) in [
        (a, b, c) for a in (i - 1, i, i + 1) for b in (j - 1, j, j + 1) for c in (k - 1, k, k + 1)]


def test_one_tag_constrains_range_and_bearing(grid, model):
    truth = (5.05, 2.05, math.radians(180))
    out = likelihood(model, seen_from(truth, [1]))[0]
    i, j, k = (int(v) for v in grid.index(*truth))
    # Same range, same cell, other heading: the bearing rules it out ...
    assert out[i, j, (k + 3) % 36] < 0.05 * out[i, j, k]
    # ... and a cell on the same bearing line but twice as far: the range does.
    assert out[i + 20, j, k] < 0.05 * out[i, j, k]


def test_unknown_ids_are_counted_not_used(model):
    out, _, _, used, unknown = likelihood(model, [(99, 1.0, 0.0, 0.0), (98, 2.0, 0.0, 0.0)])
    assert out is None and (used, unknown) == (0, 2)
    out, _, _, used, unknown = likelihood(model, [(99, 1.0, 0.0, 0.0), (1, 1.0, 0.0, 0.0)])
    assert out is not None and (used, unknown) == (1, 1)


def test_outlier_floor_keeps_every_state_possible(grid):
    floored = MeasurementModel(grid, TAGS, outlier_probability=1e-3)
    pure = MeasurementModel(grid, TAGS, outlier_probability=0.0)
    detections = seen_from((2.05, 2.95, 0.7), [1, 2])
    # eps for the range and for the bearing of each of the two detections
    assert likelihood(floored, detections)[0].min() >= 0.99e-12
    assert likelihood(pure, detections)[0].min() < 1e-30


def test_the_heading_takes_the_kalman_update(grid, model):
    # A state of the true cell whose heading is 3 degrees off with tau = 2 degrees: one exact
    # detection (sigma_b 5 degrees) pulls it by the gain tau^2 / (tau^2 + sigma_b^2).
    truth = (2.05, 2.95, math.radians(40))
    i, j, k = (int(v) for v in grid.index(*truth))
    mu = np.full((1, 1, 1), math.radians(40 - 10 * k - 3), dtype=np.float32)
    tau2 = math.radians(2.0) ** 2
    var = np.full((1, 1, 1), tau2, dtype=np.float32)
    out, mu2, var2, _, _ = model.update(seen_from(truth, [1]), (i, i + 1, j, j + 1),
                                        grid.thetas[k:k + 1], mu, var)
    gain = tau2 / (tau2 + model.bearing_noise ** 2)
    off = math.radians(3.0)
    assert float(mu2[0, 0, 0] - mu[0, 0, 0]) == pytest.approx(gain * off, rel=1e-2)
    assert float(var2[0, 0, 0]) == pytest.approx(tau2 * (1.0 - gain), rel=1e-2)
    # The bearing factor is the marginal of the heading Gaussian: a wider heading scores lower
    # at the same offset 0.
    sharp = model.update(seen_from(truth, [1]), (i, i + 1, j, j + 1), grid.thetas[k:k + 1],
                         mu + np.float32(off), var * 0.0)[0]
    wide = model.update(seen_from(truth, [1]), (i, i + 1, j, j + 1), grid.thetas[k:k + 1],
                        mu + np.float32(off), var * 25.0)[0]
    assert float(wide[0, 0, 0]) < 0.5 * float(sharp[0, 0, 0])


def test_floor_bound_holds(grid, model):
    detections = seen_from((2.05, 2.95, math.radians(40)), [1, 2])
    variance = grid.bin_width ** 2 / 12.0
    total = float(likelihood(model, detections, variance)[0].sum(dtype=np.float64))
    assert total <= model.floor_bound(detections, variance) < 20.0 * total


def test_particle_filter_factors_are_the_grid_ones(grid, model):
    detections = seen_from((2.05, 2.95, math.radians(40)), [1, 3])
    out = likelihood(model, detections)[0]
    i, j = np.meshgrid(np.arange(30, 40), np.arange(20, 35), indexing='ij')
    for k in (3, 4, 5):
        at = DetectionModel(TAGS).at_poses(grid.xs[i], grid.ys[j], np.full(i.shape, grid.thetas[k]),
                                           detections)
        assert at == pytest.approx(out[i, j, k], rel=2e-4, abs=1e-12)


def test_log_normaliser_makes_a_density():
    # The factors of one detection, integrated over its range (0..MAX_RANGE) and its bearing
    # (a full turn), are exp(log_normaliser): dividing by it makes P(z | state) a density.
    model = DetectionModel({1: (2.0, 0.0, 0.0)}, range_noise=0.05,
                           bearing_noise=math.radians(3.0))
    # Seen exactly where the map has it, the factors peak at 1.
    assert float(model.at_poses(np.zeros(1), np.zeros(1), np.zeros(1),
                                [(1, 2.0, 0.0, 0.0)])[0]) == pytest.approx(1.0)
    r = np.linspace(0.0, MAX_RANGE, 20001)
    b = np.linspace(-math.pi, math.pi, 20001)
    eps = model.outlier
    range_part = eps + (1 - eps) * np.exp(-0.5 * ((r - 2.0) / 0.05) ** 2)
    bearing_part = eps + (1 - eps) * np.exp(-0.5 * (b / math.radians(3.0)) ** 2)
    integral = np.trapz(range_part, r) * np.trapz(bearing_part, b)
    assert math.log(integral) == pytest.approx(model.log_normaliser(), abs=1e-3)


def test_to_frame_and_residuals():
    detections = [(1, 2.0, 0.0, 0.1)]
    seen = to_frame((1.0, 2.0, math.radians(90)), detections)
    assert seen[0] == pytest.approx((1, 1.0, 4.0, 0.1))
    assert reprojection_residuals((1.0, 2.0, math.radians(90)), detections, {1: (1.0, 4.5, 0.0)}) \
        == pytest.approx([0.5])
    assert reprojection_residuals((0, 0, 0), [(7, 1.0, 0.0, 0.0)], {1: (1.0, 0.0, 0.0)}) == []


@pytest.mark.parametrize('kwargs', [dict(range_noise=0), dict(bearing_noise=-1.0),
                                    dict(outlier_probability=1.0)])
def test_bad_noise(grid, kwargs):
    with pytest.raises(ValueError):
        MeasurementModel(grid, TAGS, **kwargs)


def test_bearing_wraps_around_heading_zero(grid, model):
    # From the centre of cell (10, 20) tag 1 is seen straight ahead, so the robot faces the
    # world direction to the tag, -1.47 degrees: bins 35, 0 and 1 straddle the wrap of the
    # headings.
    i, j = 10, 20
    cx, cy = grid.xs[i], grid.ys[j]
    needed = math.atan2(TAGS[1][1] - cy, TAGS[1][0] - cx)
    out = likelihood(model, [(1, math.hypot(TAGS[1][0] - cx, TAGS[1][1] - cy), 0.0, 0.0)])[0]
    for k in (35, 0, 1):
        off = math.remainder(grid.thetas[k] - needed, 2 * math.pi)
        expected = math.exp(-0.5 * (off / model.bearing_noise) ** 2)
        assert out[i, j, k] == pytest.approx(expected, rel=0.01, abs=2e-3)
    assert out[i, j, 35] > out[i, j, 1] > 0.05
