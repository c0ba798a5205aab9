import math
import os

import numpy as np
import pytest

from lab4.common.paths import PKG_DIR
from lab4.common.pose2d import compose
from lab4.localization.bag_reader import read_bag
from lab4.localization.grid import Grid, GridError
from lab4.localization.grid_filter import GridFilter, Residuals
from lab4.localization.tag_map import load_tags
from lab4.localization.trajectory_score import TRUTH_COLUMNS, position_error, read_columns

TAGS = {1: (3.0, 2.0, 0.3), 2: (1.0, 5.0, 0.3), 3: (6.0, 6.0, 0.3)}
START = (1.65, 0.15, math.radians(90))


def seen_from(pose, tag_ids):
    x, y, theta = pose
    c, s = math.cos(theta), math.sin(theta)
    return tuple((t, c * (TAGS[t][0] - x) + s * (TAGS[t][1] - y),
                  -s * (TAGS[t][0] - x) + c * (TAGS[t][1] - y), 0.0) for t in tag_ids)


@pytest.fixture(scope='module')
def grid():
    return Grid()


def test_known_start_prior_is_the_start_cell(grid):
    f = GridFilter(grid, TAGS)
    index, pose, probability = f.estimate()
    assert index == (17, 2, 10)
    assert pose == pytest.approx(START, abs=1e-6)
    assert float(f.belief.sum()) == pytest.approx(1.0, abs=1e-5)


def test_known_start_prior_wraps_around_heading_zero(grid):
    f = GridFilter(grid, TAGS, start=(1.65, 0.15, 0.0))
    assert f.estimate()[0] == (17, 2, 1)
    per_bin = f.belief.sum(axis=(0, 1), dtype=np.float64)
    assert per_bin[35] == pytest.approx(per_bin[1], rel=1e-5) and per_bin[35] > 0.05


def test_belief_floor_keeps_every_state_reachable(grid):
    # Without the outlier floor most states score 0; belief_floor puts them back at floor / size.
    f = GridFilter(grid, TAGS, outlier_probability=0.0, belief_floor=1e-6)
    assert f.measurement(1.0, seen_from(START, [1, 2])) is not None
    assert float(f.belief.min()) == pytest.approx(1e-6 / grid.size, rel=1e-3)
    assert float(f.belief.sum(dtype=np.float64)) == pytest.approx(1.0, abs=1e-5)


def test_unknown_start_is_uniform(grid):
    f = GridFilter(grid, TAGS, initial_pose='unknown')
    assert float(f.belief.max()) == pytest.approx(1.0 / grid.size)
    assert float(f.belief.min()) == pytest.approx(1.0 / grid.size)


def test_start_outside_the_grid(grid):
    with pytest.raises(GridError, match='outside the grid'):
        GridFilter(grid, TAGS, start=(12.0, 1.0, 0.0))


def test_motion_is_accumulated_until_it_matters(grid):
    f = GridFilter(grid, TAGS, translation_step=0.06)
    assert f.odometry(1.0, 0.03, 0.0, 0.0) is None
    step = f.odometry(2.0, 0.3, 0.0, 0.0)   # 0.3 m forward, facing +y
    assert step.kind == 'motion' and step.detections is None
    assert step.index == (17, 5, 10)
    assert step.pose[:2] == pytest.approx((1.65, 0.45), abs=0.02)
    assert step.odom_world == pytest.approx((1.65, 0.45, math.radians(90)))


def test_measurement_is_scored_at_the_pending_pose(grid):
    # Unknown start: only the measurement says where the robot is. It drove 0.3 m and turned
    # 20 degrees (below the motion steps set here) after the odometry origin; the detections are
    # from where it is now. A state s stands for s (+) pending, so the belief must peak at the
    # state the robot was in at the origin, 3 cells and 2 bins away from where it is now.
    f = GridFilter(grid, TAGS, initial_pose='unknown', translation_step=1.0,
                   rotation_step=math.radians(30))
    f.odometry(0.0, 0.0, 0.0, 0.0)
    origin = (4.05, 3.05, math.radians(30))
    pending = (0.3, 0.04, math.radians(20))
    truth = compose(origin, pending)
    assert f.odometry(1.0, *pending) is None
    step = f.measurement(1.1, seen_from(truth, [1, 2, 3]))
    assert step.kind == 'measurement'
    assert np.unravel_index(f.belief.argmax(), grid.shape) == tuple(grid.index(*origin))
    assert step.index == tuple(int(v) for v in grid.one_based(*grid.index(*truth)))
    assert math.hypot(step.pose[0] - truth[0], step.pose[1] - truth[1]) < 0.05
    assert abs(math.remainder(step.pose[2] - truth[2], 2 * math.pi)) < math.radians(5)


def test_collapse_guard_skips_impossible_measurement(grid):
    warnings = []
    f = GridFilter(grid, TAGS, outlier_probability=0.0, belief_floor=0.0, warn=warnings.append)
    before = f.belief.copy()
    # Tag 1 reported 40 m away: no state of the known-start belief can see that.
    assert f.measurement(1.0, ((1, 40.0, 0.0, 0.0),)) is None
    assert f.counts['collapsed'] == 1 and f.counts['measurement'] == 0
    assert np.array_equal(f.belief, before)
    assert warnings and 'skipped' in warnings[0]
    # The filter goes on: a consistent measurement is taken.
    step = f.measurement(2.0, seen_from(START, [1, 2]))
    assert step is not None and f.counts['measurement'] == 1
    assert float(f.belief.sum()) == pytest.approx(1.0, abs=1e-5)


def test_collapse_guard_catches_a_posterior_sum_too_small_to_normalise(grid):
    # Pure Gaussians, no floor: two detections 0.38 m and 30 degrees off leave the one-cell prior
    # a posterior sum below float32's smallest normal number. Dividing by it would overflow to
    # inf and turn the belief into NaN for the rest of the run; the guard must skip it instead.
    warnings = []
    f = GridFilter(grid, TAGS, outlier_probability=0.0, belief_floor=0.0, initial_sigma_xy=0.0,
                   initial_sigma_theta=0.0, warn=warnings.append)
    before = f.belief.copy()
    detections = []
    for tag_id, x, y, z in seen_from(START, [1, 2]):
        r, b = math.hypot(x, y) + 0.38, math.atan2(y, x) + math.radians(30.5)
        detections.append((tag_id, r * math.cos(b), r * math.sin(b), z))
    assert f.measurement(1.0, detections) is None
    assert f.counts['collapsed'] == 1 and warnings and 'skipped' in warnings[0]
    assert np.array_equal(f.belief, before)


def test_outlier_floor_survives_a_bad_detection(grid):
    f = GridFilter(grid, TAGS)
    step = f.measurement(1.0, ((1, 40.0, 0.0, 0.0),) + seen_from(START, [2]))
    assert step is not None and f.counts['collapsed'] == 0
    assert step.index[:2] in [(a, b) for a in (16, 17, 18) for b in (1, 2, 3)]


def test_unknown_tag_ids_are_skipped_and_counted(grid):
    warnings = []
    f = GridFilter(grid, TAGS, warn=warnings.append)
    assert f.measurement(1.0, ((77, 1.0, 0.0, 0.0),)) is None
    step = f.measurement(2.0, ((78, 1.0, 0.0, 0.0),) + seen_from(START, [1]))
    assert step is not None
    assert f.counts['unknown_tags'] == 2 and f.counts['no_known_tag'] == 1
    assert f.counts['detections'] == 1
    assert '77' in warnings[0] and '78' in warnings[1]
    f.measurement(3.0, ((77, 1.0, 0.0, 0.0), (78, 1.0, 0.0, 0.0)))
    assert len(warnings) == 2 and f.counts['unknown_tags'] == 4   # each id is reported once


def test_mean_estimate_is_between_cells(grid):
    f = GridFilter(grid, TAGS, initial_pose='unknown')
    truth = (4.10, 3.00, math.radians(30))   # on a cell corner
    for n in range(3):
        f.measurement(float(n), seen_from(truth, [1, 2, 3]))
    _, pose, _ = f.estimate()
    f.estimate_mode = 'cell'
    _, centre, _ = f.estimate()
    assert math.hypot(pose[0] - truth[0], pose[1] - truth[1]) < \
        math.hypot(centre[0] - truth[0], centre[1] - truth[1])


@pytest.fixture(scope='module')
def lab4_runs(lab4_bag, course_data):
    stream = read_bag(lab4_bag)
    tags = load_tags(os.path.join(course_data, 'tag_groundtruth.csv'))
    runs = {}
    for mode in ('known', 'unknown'):
        f = GridFilter(Grid(), tags, initial_pose=mode)
        residuals = Residuals(tags)
        steps = []
        for step in f.run(stream.events):
            residuals.add(step)
            steps.append(step)
        runs[mode] = (steps, residuals, f.counts)
    return runs, stream.events[0].stamp


def test_lab4_every_array_is_a_measurement_step(lab4_runs):
    runs, _ = lab4_runs
    steps, _, counts = runs['known']
    assert counts['measurement'] == 610 and counts['detections'] == 913
    assert counts['collapsed'] == 0 and counts['unknown_tags'] == 0
    assert len(steps) == counts['steps'] == counts['motion'] + counts['measurement']
    stamps = [s.stamp for s in steps]
    assert stamps == sorted(stamps)


def test_lab4_filter_beats_odometry(lab4_runs):
    runs, _ = lab4_runs
    summary = runs['known'][1].summary()
    (filter_median, filter_p95), (odom_median, odom_p95) = summary.posterior, summary.odometry
    assert filter_median < 0.5 * odom_median
    assert filter_p95 < odom_p95
    # The prior has not seen the detection it is scored on: it cannot fit it better than the
    # posterior does, but must still beat odometry alone.
    predictive_median, predictive_p95 = summary.predictive
    assert filter_median < predictive_median < 0.5 * odom_median
    assert predictive_p95 < odom_p95


def test_lab4_global_mode_joins_known_start_trajectory(lab4_runs):
    runs, first = lab4_runs
    known, unknown = runs['known'][0], runs['unknown'][0]
    assert [s.stamp for s in known] == [s.stamp for s in unknown]
    joined = [s.stamp - first for s, g in zip(known, unknown)
              if math.hypot(s.pose[0] - g.pose[0], s.pose[1] - g.pose[1]) > 0.2
              or abs(math.remainder(s.pose[2] - g.pose[2], 2 * math.pi)) > math.radians(15)]
    # Every step after the first 5 s of the bag agrees with the known-start run.
    assert not joined or max(joined) < 5.0


def test_synthetic_bag_tracks_the_truth():
    bag = os.path.join(PKG_DIR, 'data', 'synthetic.bag')
    truth_csv = os.path.join(PKG_DIR, 'data', 'synthetic_truth.csv')
    if not (os.path.exists(bag) and os.path.exists(truth_csv)):
        pytest.skip('no synthetic bag in data/')
    tags = load_tags(os.path.join(PKG_DIR, 'data', 'synthetic_tags.csv'))
    truth = read_columns(truth_csv, TRUTH_COLUMNS)
    steps = list(GridFilter(Grid(), tags).run(read_bag(bag).events))
    estimate = {'stamp': np.array([s.stamp for s in steps]),
                'x': np.array([s.pose[0] for s in steps]),
                'y': np.array([s.pose[1] for s in steps])}
    inside, errors, _ = position_error(estimate, truth)
    assert inside.all()
    # Issue 4's bounds (the rostest asserts them again on the node's published estimates).
    assert np.median(errors) <= 0.10
    assert np.percentile(errors, 95) <= 0.25
