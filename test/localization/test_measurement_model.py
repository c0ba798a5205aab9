import math

import numpy as np
import pytest

from lab4.localization.grid import Grid
from lab4.localization.measurement_model import MeasurementModel, reprojection_residuals, to_frame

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


def test_true_pose_beats_wrong_poses(grid, model):
    truth = (2.05, 2.95, math.radians(40))
    likelihood, used, unknown = model.likelihood(seen_from(truth, [1, 2]))
    assert (used, unknown) == (2, 0)
    i, j, k = (int(v) for v in grid.index(*truth))
    best = likelihood[i, j, k]
    assert best > 0.9
    for wrong in [(i + 3, j, k), (i, j - 4, k), (i, j, (k + 2) % 36), (70, 60, 0)]:
        assert likelihood[wrong] < 0.2 * best
    assert np.unravel_index(likelihood.argmax(), grid.shape) in [
        (a, b, c) for a in (i - 1, i, i + 1) for b in (j - 1, j, j + 1) for c in (k - 1, k, k + 1)]


def test_one_tag_constrains_range_and_bearing(grid, model):
    truth = (5.05, 2.05, math.radians(180))
    likelihood, _, _ = model.likelihood(seen_from(truth, [1]))
    i, j, k = (int(v) for v in grid.index(*truth))
    # Same range, same cell, other heading: the bearing rules it out ...
    assert likelihood[i, j, (k + 3) % 36] < 0.05 * likelihood[i, j, k]
    # ... and a cell on the same bearing line but twice as far: the range does.
    assert likelihood[i + 20, j, k] < 0.05 * likelihood[i, j, k]


def test_unknown_ids_are_counted_not_used(model):
    likelihood, used, unknown = model.likelihood([(99, 1.0, 0.0, 0.0), (98, 2.0, 0.0, 0.0)])
    assert likelihood is None and (used, unknown) == (0, 2)
    likelihood, used, unknown = model.likelihood([(99, 1.0, 0.0, 0.0), (1, 1.0, 0.0, 0.0)])
    assert likelihood is not None and (used, unknown) == (1, 1)


def test_outlier_floor_keeps_every_state_possible(grid):
    floored = MeasurementModel(grid, TAGS, outlier_probability=1e-3)
    pure = MeasurementModel(grid, TAGS, outlier_probability=0.0)
    detections = seen_from((2.05, 2.95, 0.7), [1, 2])
    # eps for the range and for the bearing of each of the two detections
    assert floored.likelihood(detections)[0].min() >= 0.99e-12
    assert pure.likelihood(detections)[0].min() == 0.0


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
    # headings and of the bearing table.
    i, j = 10, 20
    cx, cy = grid.xs[i], grid.ys[j]
    needed = math.atan2(TAGS[1][1] - cy, TAGS[1][0] - cx)
    likelihood, _, _ = model.likelihood([(1, math.hypot(TAGS[1][0] - cx, TAGS[1][1] - cy), 0.0, 0.0)])
    for k in (35, 0, 1):
        off = math.remainder(grid.thetas[k] - needed, 2 * math.pi)
        expected = math.exp(-0.5 * (off / model.bearing_noise) ** 2)
        assert likelihood[i, j, k] == pytest.approx(expected, rel=0.05, abs=2e-3)
    assert likelihood[i, j, 35] > likelihood[i, j, 1] > 0.05
