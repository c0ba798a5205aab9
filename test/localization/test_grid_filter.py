import math
import os

import numpy as np
import pytest

from lab4.common.paths import PKG_DIR
from lab4.common.pose2d import between, compose
from lab4.localization.bag_reader import read_bag
from lab4.localization.grid import Grid, GridError
from lab4.localization.bag_reader import OdomEvent, TagEvent
from lab4.localization.grid_filter import GridFilter
from lab4.localization.localizer import NO_CELL, Residuals
from lab4.localization.settings import filter_arguments, load_defaults, make_grid
from lab4.localization.tag_map import load_tags
from lab4.localization.trajectory_score import TRUTH_COLUMNS, position_error, read_columns
from scene import START, TAGS, seen_from


@pytest.fixture(scope='module')
def grid():
    return Grid()


def test_known_start_prior_is_the_start_cell(grid):
    f = GridFilter(grid, TAGS)
    index, pose, probability = f.estimate()
    assert index == (17, 2, 10)
    assert pose == pytest.approx(START, abs=1e-6)
    assert float(f.belief.sum(dtype=np.float64)) == pytest.approx(1.0, abs=1e-5)
    # The filter's grid is the reported one with a 1 m margin: 10 cells more on each side.
    assert f.states.shape == (120, 100, 36) and f.belief.shape == f.states.shape


@pytest.mark.parametrize('degrees, bin_', [(0.0, 1), (-3.0, 1), (357.0, 1), (4.9, 1),
                                           (5.1, 2), (181.0, 19)])
def test_known_start_heading_is_kept_exactly_and_binned_near_zero(grid, degrees, bin_):
    # The heading within a bin is kept (bins are centred on k x 10 degrees + the start's own
    # offset), so the estimate is the start heading itself, whichever bin prints.
    f = GridFilter(grid, TAGS, start=(1.65, 0.15, math.radians(degrees)))
    index, pose, _ = f.estimate()
    assert index[2] == bin_
    assert math.remainder(pose[2] - math.radians(degrees), 2 * math.pi) == \
        pytest.approx(0.0, abs=1e-9)


def test_belief_floor_keeps_every_state_reachable(grid):
    # Without the outlier floor most states score 0; belief_floor puts them back at floor / size.
    f = GridFilter(grid, TAGS, outlier_probability=0.0, belief_floor=1e-6)
    assert f.measurement(1.0, seen_from(START, [1, 2])) is not None
    assert float(f.belief.min()) == pytest.approx(1e-6 / f.states.size, rel=1e-3)
    assert float(f.belief.sum(dtype=np.float64)) == pytest.approx(1.0, abs=1e-5)


def test_unknown_start_is_uniform_over_the_reported_area(grid):
    f = GridFilter(grid, TAGS, initial_pose='unknown')
    inside = f.belief[f.pad:f.pad + grid.nx, f.pad:f.pad + grid.ny]
    assert float(inside.max()) == pytest.approx(1.0 / grid.size)
    assert float(inside.min()) == pytest.approx(1.0 / grid.size)
    assert float(f.belief.sum(dtype=np.float64)) == pytest.approx(1.0, abs=1e-5)
    assert f.belief_xy().shape == (grid.nx, grid.ny)
    assert float(f.belief_xy().sum()) == pytest.approx(1.0, abs=1e-5)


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
    assert np.unravel_index(f.belief.argmax(), f.states.shape) == tuple(f.states.index(*origin))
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
    # Pure Gaussians, no floor: a detection 1.9 m too far for the one-state prior leaves a
    # posterior sum of exp(-722), below the smallest normal float. Dividing by it would overflow
    # to inf and turn the belief into NaN for the rest of the run; the guard must skip it instead.
    warnings = []
    f = GridFilter(grid, TAGS, outlier_probability=0.0, belief_floor=0.0, initial_sigma_xy=0.0,
                   initial_sigma_theta=0.0, range_noise=0.05, warn=warnings.append)
    before = f.belief.copy()
    tag_id, x, y, z = seen_from(START, [1])[0]
    r, b = math.hypot(x, y) + 1.9, math.atan2(y, x)
    f.measurement(0.5, ((tag_id, r * math.cos(b), r * math.sin(b), z),))
    assert 0.0 < math.exp(-0.5 * (1.9 / 0.05) ** 2) < np.finfo(np.float64).tiny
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
def lab4_runs(lab4_bag, course_file):
    stream = read_bag(lab4_bag)
    tags = load_tags(course_file('tag_groundtruth.csv'))
    runs = {}
    params = load_defaults()
    for mode in ('known', 'unknown'):
        f = GridFilter(make_grid(params), tags, initial_pose=mode, **filter_arguments(params))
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
    # Issue 12: the predictive residual at least 25 % below the 0.066 m of the filter before it.
    assert predictive_median < 0.75 * 0.066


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
    params = load_defaults()
    steps = list(GridFilter(make_grid(params), tags, **filter_arguments(params)).run(
        read_bag(bag).events))
    estimate = {'stamp': np.array([s.stamp for s in steps]),
                'x': np.array([s.pose[0] for s in steps]),
                'y': np.array([s.pose[1] for s in steps])}
    inside, errors, _ = position_error(estimate, truth)
    assert inside.all()
    # Issue 12's bounds at the default resolution (the rostest asserts issue 4's looser ones
    # again on the node's published estimates).
    assert np.median(errors) < 0.06
    assert errors.max() < 0.30


def drive(path, odometry_turn, tags, tag_every=5):
    """Events of a robot at the world poses `path` (from the start pose) whose odometry turns
    `odometry_turn` rad per step more than it does, seeing `tags` (exactly) every tag_every-th
    pose."""
    events = []
    odom_heading = 0.0
    odom = (0.0, 0.0, 0.0)
    for n, pose in enumerate(path):
        if n:
            dx, dy, dtheta = between(path[n - 1], pose)
            odom_heading = odom[2] + dtheta + odometry_turn
            c, s = math.cos(odom[2]), math.sin(odom[2])
            odom = (odom[0] + c * dx - s * dy, odom[1] + s * dx + c * dy, odom_heading)
        events.append(OdomEvent(float(n), odom[0], odom[1], odom[2]))
        if n % tag_every == tag_every - 1:
            events.append(TagEvent(n + 0.5, seen_from(pose, tags)))
    return events


def test_edge_does_not_hold_the_estimate_when_odometry_drifts_out(grid):
    # The robot drives east 0.25 m from the bottom edge of the area (row 3); its odometry turns
    # right, out of the area, by 2 degrees per 5 cm. The tags keep it inside: the printed row
    # must never be the edge row 1 (a wall at the edge used to hold belief there), and the
    # estimate follows the truth while odometry alone leaves the area.
    path = [(1.0 + 0.05 * n, 0.25, 0.0) for n in range(100)]
    start = path[0]
    events = drive(path, math.radians(-2.0), [1, 3])
    f = GridFilter(grid, TAGS, **dict(filter_arguments(load_defaults()), start=start))
    steps = list(f.run(events))
    assert compose(start, steps[-1].odom)[1] < -1.0
    assert min(s.index[1] for s in steps) >= 2
    last = steps[-1].pose
    assert math.hypot(last[0] - path[-1][0], last[1] - path[-1][1]) < 0.1


def test_an_estimate_in_the_margin_prints_the_edge_cell(grid):
    # Known start at the bottom edge facing -y, then 0.4 m of odometry and no tag: the belief
    # moves into the margin (y = -0.25) and keeps its shape; the printed row is the edge row.
    f = GridFilter(grid, TAGS, start=(5.05, 0.15, -math.pi / 2))
    step = f.odometry(1.0, 0.4, 0.0, 0.0)
    assert step.pose[1] == pytest.approx(-0.25, abs=0.02)
    assert step.index[:2] == (51, 1)
    assert float(f.belief.sum(dtype=np.float64)) == pytest.approx(1.0, abs=1e-5)


def test_belief_that_drives_off_the_whole_grid_restarts_global(grid):
    warnings = []
    f = GridFilter(grid, TAGS, start=(5.05, 0.15, -math.pi / 2), translation_noise=0.0,
                   warn=warnings.append)
    f.odometry(1.0, 3.0, 0.0, 0.0)   # 3 m south, far past the 1 m margin
    assert f.counts['left_grid'] == 1 and 'drove off the grid' in warnings[0]
    assert float(f.belief.sum(dtype=np.float64)) == pytest.approx(1.0, abs=1e-5)
    assert float(f.belief_xy().max()) == pytest.approx(float(f.belief_xy().min()), rel=1e-5)


def _series(localizer, events):
    return [(s.index, s.pose, s.probability) for s in localizer.run(events)]


def test_sparse_steps_equal_the_dense_filter_on_the_synthetic_bag():
    # The listed states (active_threshold 1e-6; the floor scored only when it could matter)
    # against every state of the grid scored by every measurement (0): the same printed cells
    # at every step, poses within 1 mm and 0.05 degrees, probabilities within 1e-4. Known start
    # and global mode over the shipped bag's first 40 s at 25 cm / 30 degrees (the dense filter
    # lists all 23,040 states; at 10 cm it would take minutes).
    tags = load_tags(os.path.join(PKG_DIR, 'data', 'synthetic_tags.csv'))
    events = read_bag(os.path.join(PKG_DIR, 'data', 'synthetic.bag')).events
    first = events[0].stamp
    chosen = [e for e in events if e.stamp - first < 40.0]
    p = dict(load_defaults(), cell=0.25, heading_bins=12)
    for mode in ('known', 'unknown'):
        arguments = dict(filter_arguments(p), initial_pose=mode)
        sparse = GridFilter(make_grid(p), tags, **arguments)
        dense = GridFilter(make_grid(p), tags, **dict(arguments, active_threshold=0.0))
        a, b = _series(sparse, chosen), _series(dense, chosen)
        assert len(a) == len(b) > 100
        assert [s[0] for s in a] == [s[0] for s in b]
        for (_, pa, qa), (_, pb, qb) in zip(a, b):
            assert math.hypot(pa[0] - pb[0], pa[1] - pb[1]) < 1e-3
            assert abs(math.remainder(pa[2] - pb[2], 2 * math.pi)) < math.radians(0.05)
            assert abs(qa - qb) < 1e-4
        assert dense.state.size == dense.states.size
        assert sparse.largest_belief < 0.1 * sparse.states.size


def test_a_lost_filter_finds_the_robot_again_through_the_floor(grid):
    # Known start, then detections from a pose 3 m away (a kidnapped robot): the listed states
    # explain them badly, so the floor's states are scored too, and the belief moves there.
    f = GridFilter(grid, TAGS)
    truth = (4.55, 3.35, math.radians(-60))
    for n in range(4):
        step = f.measurement(float(n), seen_from(truth, [1, 2, 3]))
    assert f.counts['dense_updates'] >= 1
    assert math.hypot(step.pose[0] - truth[0], step.pose[1] - truth[1]) < 0.05
    assert abs(math.remainder(step.pose[2] - truth[2], 2 * math.pi)) < math.radians(3)
    assert f.state.size < 100


def test_one_update_equals_a_large_particle_filter(grid):
    # The grid's posterior after a motion and a measurement of a wide prior (10 cm, 8 degrees:
    # one state, narrower than SPLIT) by one tag (an arc of poses, which that state's Gaussian
    # cannot follow exactly) against 200,000 particles with the same models: means within 5 mm
    # and 0.4 degree, spreads within 10 % (measured: 3.4 mm, 0.30 degree, 7.7 %).
    from lab4.localization.particle_filter import ParticleFilter
    arguments = dict(start=(2.05, 2.95, math.radians(40)), initial_sigma_xy=0.1,
                     initial_sigma_theta=math.radians(8), range_noise=0.05,
                     bearing_noise=math.radians(1.5))
    g = GridFilter(grid, TAGS, **arguments)
    pf = ParticleFilter(grid, TAGS, particles=200000, seed=3, **arguments)
    truth = (2.35, 2.97, math.radians(45))
    for f in (g, pf):
        f.odometry(1.0, 0.3, 0.0, 0.0)
        f.measurement(2.0, seen_from(truth, [1]))
    x, y, theta = g.state.poses()
    w = g.state.weights / g.state.weights.sum()
    grid_mean = np.array([w @ x, w @ y, w @ theta])
    particles = np.stack([pf.x, pf.y, pf.theta])
    pf_mean = particles @ pf.weights
    assert abs(grid_mean[0] - pf_mean[0]) < 0.005 and abs(grid_mean[1] - pf_mean[1]) < 0.005
    assert abs(math.remainder(grid_mean[2] - pf_mean[2], 2 * math.pi)) < math.radians(0.4)
    own = g.state.fields[4:][np.array([0, 3])]
    grid_sd = np.sqrt(((np.stack([x, y]) - grid_mean[:2, None]) ** 2 + own) @ w)
    pf_sd = np.sqrt(((particles[:2] - pf_mean[:2, None]) ** 2) @ pf.weights)
    assert grid_sd == pytest.approx(pf_sd, rel=0.1)


def test_global_mode_starts_on_the_whole_area_then_shrinks_to_the_support(grid):
    f = GridFilter(grid, TAGS, initial_pose='unknown')
    assert f.state.size == 0 and f.state.floor_count == grid.size
    truth = (4.05, 3.05, math.radians(30))
    for n in range(3):
        f.measurement(float(n), seen_from(truth, [1, 2, 3]))
    assert f.state.size < 0.01 * grid.size
    assert math.hypot(f.estimate()[1][0] - truth[0], f.estimate()[1][1] - truth[1]) < 0.05


def test_a_filter_locked_on_the_wrong_place_is_pulled_back_by_consistent_detections(grid):
    # Tracking at the known start for 120 arrays, then the robot is at the start's mirror image
    # across the line through tags 1 and 2, turned: its ranges to both tags are the start's, its
    # bearings are not. So every detection fits the locked belief half well (range right, bearing
    # an outlier), and the floor's bound never scores the floor: without the recovery (ratio 0)
    # the filter stays 4.3 m off for good. With it the fast fit average leaves the slow one
    # after four arrays, the global belief competes and the truth wins.
    truth = (5.226, 2.534, math.radians(200))
    arrays = ([seen_from(START, [t]) for t in (1, 2) * 60]
              + [seen_from(truth, [t]) for t in (1, 2) * 6])
    locked = GridFilter(grid, TAGS, recovery_ratio=0.0)
    recovering = GridFilter(grid, TAGS)
    for n, array in enumerate(arrays):
        stuck = locked.measurement(float(n), array)
        step = recovering.measurement(float(n), array)
    assert recovering.counts['recoveries'] >= 1 and locked.counts['recoveries'] == 0
    assert math.hypot(step.pose[0] - truth[0], step.pose[1] - truth[1]) < 0.05
    assert abs(math.remainder(step.pose[2] - truth[2], 2 * math.pi)) < math.radians(3)
    assert math.hypot(stuck.pose[0] - truth[0], stuck.pose[1] - truth[1]) > 4.0
    assert recovering.state.size < 100


def test_one_outlier_array_does_not_move_a_tracking_filter(grid):
    f = GridFilter(grid, TAGS)
    for n in range(10):
        f.measurement(float(n), seen_from(START, [1, 2]))
    before = f.estimate()[1]
    wrong = f.measurement(10.0, seen_from((5.0, 4.0, 1.0), [3]))
    assert f.counts['recoveries'] == 0 and f.counts['dense_updates'] == 0
    assert math.hypot(wrong.pose[0] - before[0], wrong.pose[1] - before[1]) < 0.01
    after = f.measurement(11.0, seen_from(START, [1]))
    assert math.hypot(after.pose[0] - START[0], after.pose[1] - START[1]) < 0.02


def test_mix_global_mixes_the_uniform_belief_in(grid):
    f = GridFilter(grid, TAGS)
    f.mix_global(0.25)
    area = f.belief[f.pad:f.pad + grid.nx, f.pad:f.pad + grid.ny]
    assert float(f.state.weights.sum()) == pytest.approx(0.75)
    assert float(area.min()) == pytest.approx(0.25 / grid.size)
    assert float(f.belief.sum(dtype=np.float64)) == pytest.approx(1.0, abs=1e-9)
    for share in (0.0, 1.0):   # share 1 is global_reset()
        with pytest.raises(ValueError, match='share must be in'):
            f.mix_global(share)


def _spd(covariance):
    return (np.allclose(covariance, covariance.T, rtol=0.0, atol=1e-15)
            and np.linalg.eigvalsh(covariance).min() > 0.0)


def test_covariance_grows_while_no_tag_is_seen_and_shrinks_when_one_is(grid):
    # Driving ahead from the start with no tag in view, then seeing two tags at once: the
    # covariance (what amcl_pose publishes) is symmetric positive definite throughout, larger
    # after every motion step and smaller after the measurement.
    f = GridFilter(grid, TAGS)
    before = f.covariance()
    assert _spd(before)
    pose = START
    for n in range(1, 11):
        assert f.odometry(float(n), 0.0, 0.1 * n, 0.0) is not None
        pose = compose(START, (0.1 * n, 0.0, 0.0))
        after = f.covariance()
        assert _spd(after)
        assert np.linalg.det(after) > np.linalg.det(before)
        assert np.trace(after[:2, :2]) > np.trace(before[:2, :2])
        before = after
    assert f.measurement(11.0, seen_from(pose, [1, 2])) is not None
    after = f.covariance()
    assert _spd(after)
    assert np.linalg.det(after) < 0.5 * np.linalg.det(before)
    assert np.all(np.diag(after) < np.diag(before))


def test_covariance_on_the_synthetic_bag_shrinks_with_tags_and_grows_without():
    bag = os.path.join(PKG_DIR, 'data', 'synthetic.bag')
    tags = load_tags(os.path.join(PKG_DIR, 'data', 'synthetic_tags.csv'))
    params = load_defaults()
    f = GridFilter(make_grid(params), tags, **filter_arguments(params))
    before = f.covariance()
    ratios = {'motion': [], 'measurement': []}
    for event in read_bag(bag).events:
        step = f.feed(event)
        after = f.covariance()
        if step is not None:
            assert _spd(after), step
            ratios[step.kind].append(np.linalg.det(after) / np.linalg.det(before))
        before = after
    motion, measurement = (np.array(ratios[k]) for k in ('motion', 'measurement'))
    assert len(motion) > 200 and len(measurement) > 300
    # Every motion adds noise; a measurement can widen the belief only by moving its mean
    # across a spread-out belief (2 of the bag's 389).
    assert (motion > 1.0).all()
    assert (measurement < 1.0).mean() >= 0.98 and np.median(measurement) < 0.9


def test_covariance_is_carried_through_the_pending_motion(grid):
    # 5 cm ahead (below the 6 cm step): still pending, so the heading's spread turns into a
    # sideways one by the Jacobian of compose, which sampling the start's Gaussian agrees with.
    f = GridFilter(grid, TAGS, initial_sigma_xy=0.02, initial_sigma_theta=math.radians(10))
    start = f.covariance()
    assert f.odometry(1.0, 0.05, 0.0, 0.0) is None
    rng = np.random.default_rng(0)
    samples = rng.multivariate_normal(START, start, 200000).T
    x, y, theta = samples
    moved = np.stack([x + 0.05 * np.cos(theta), y + 0.05 * np.sin(theta), theta])
    assert f.covariance() == pytest.approx(np.cov(moved), rel=0.02, abs=2e-5)
    assert f.covariance()[0, 0] > start[0, 0] + 0.9 * 0.05 ** 2 * start[2, 2]


def test_reseed_is_the_gaussian_of_the_given_pose_now(grid):
    f = GridFilter(grid, TAGS)
    assert f.odometry(1.0, 0.04, 0.0, 0.02) is None   # pending: the pose given is of now
    pose = (4.0, 3.0, math.radians(-120))
    covariance = np.array([[0.04, 0.01, 0.0], [0.01, 0.09, 0.005], [0.0, 0.005, 0.05]])
    f.reseed(pose, covariance)
    assert f.pending == (0.0, 0.0, 0.0)
    assert f.estimate()[1] == pytest.approx(pose, abs=1e-3)
    assert f.covariance() == pytest.approx(covariance, rel=0.02, abs=2e-4)
    # The next motion moves it from there.
    step = f.odometry(2.0, 0.04 + 0.3, 0.0, 0.02)
    assert step.pose[:2] == pytest.approx(compose(pose, (0.3, 0.0, 0.0))[:2], abs=0.02)


@pytest.mark.parametrize('pose, covariance', [
    ((4.0, 3.0, 0.0), np.diag([0.04, -0.01, 0.05])),
    ((4.0, 3.0, 0.0), np.array([[0.04, 0.02, 0.0], [0.0, 0.04, 0.0], [0.0, 0.0, 0.05]])),
    ((4.0, 3.0, 0.0), np.diag([0.04, np.nan, 0.05])),
    ((40.0, 3.0, 0.0), np.diag([0.04, 0.04, 0.05])),
    ((float('nan'), 3.0, 0.0), np.diag([0.04, 0.04, 0.05]))])
def test_reseed_rejects_a_bad_pose_or_covariance(grid, pose, covariance):
    f = GridFilter(grid, TAGS)
    with pytest.raises(ValueError):
        f.reseed(pose, covariance)
    assert f.estimate()[1] == pytest.approx(START)


def test_a_uniform_belief_has_no_most_likely_cell_and_its_mean_as_the_pose(grid):
    # Global mode before its first measurement, and after global_reset(): every state of the
    # area is as likely as any, so no cell is the most likely (NO_CELL, 0 0 0) and the pose is
    # the uniform belief's mean, the area's centre, whatever motion is pending; the probability
    # is each state's.
    for reset in (False, True):
        f = GridFilter(grid, TAGS, initial_pose='known' if reset else 'unknown',
                       translation_step=0.06)
        if reset:
            f.global_reset()
        assert f.odometry(0.5, 0.03, 0.0, 0.05) is None       # pending, no step yet
        index, pose, probability = f.estimate()
        assert index == NO_CELL
        assert pose == (5.0, 4.0, 0.0)
        assert probability == pytest.approx(1.0 / grid.size)
        step = f.odometry(1.0, 0.1, 0.0, 0.3)                 # a motion step
        assert step.index == NO_CELL and step.pose == (5.0, 4.0, 0.0)
        measured = f.measurement(2.0, seen_from(START, [1, 2, 3]))
        assert measured.prior == (5.0, 4.0, 0.0)               # scored against the mean
        assert measured.index != NO_CELL and min(measured.index) >= 1
        assert math.hypot(measured.pose[0] - START[0], measured.pose[1] - START[1]) < 0.5


def test_global_reset_is_uniform_over_the_area_and_finds_the_robot_again(grid):
    f = GridFilter(grid, TAGS)
    f.global_reset()
    inside = f.belief[f.pad:f.pad + grid.nx, f.pad:f.pad + grid.ny]
    assert float(inside.min()) == pytest.approx(1.0 / grid.size)
    assert float(inside.max()) == pytest.approx(1.0 / grid.size)
    assert np.diag(f.covariance()) == pytest.approx([100.0 / 12, 64.0 / 12,
                                                     (2 * math.pi) ** 2 / 12])
    truth = (4.05, 3.05, math.radians(30))
    for n in range(3):
        f.measurement(float(n), seen_from(truth, [1, 2, 3]))
    assert math.hypot(f.estimate()[1][0] - truth[0], f.estimate()[1][1] - truth[1]) < 0.05
    assert np.trace(f.covariance()[:2, :2]) < 0.01
