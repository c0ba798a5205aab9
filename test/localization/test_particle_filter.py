import math
import os

import numpy as np
import pytest

from lab4.common.paths import PKG_DIR
from lab4.localization.bag_reader import read_bag
from lab4.localization.grid import Grid
from lab4.localization.particle_filter import ParticleFilter
from lab4.localization.settings import filter_arguments, load_defaults, make_grid
from lab4.localization.tag_map import load_tags
from lab4.localization.trajectory_score import TRUTH_COLUMNS, position_error, read_columns
from scene import START, TAGS, seen_from


@pytest.fixture(scope='module')
def synthetic():
    tags = load_tags(os.path.join(PKG_DIR, 'data', 'synthetic_tags.csv'))
    events = read_bag(os.path.join(PKG_DIR, 'data', 'synthetic.bag')).events
    truth = read_columns(os.path.join(PKG_DIR, 'data', 'synthetic_truth.csv'), TRUTH_COLUMNS)
    return tags, events, truth


def _run(synthetic, seed, particles=2000):
    tags, events, _ = synthetic
    params = load_defaults()
    pf = ParticleFilter(make_grid(params), tags, particles=particles, seed=seed,
                        **filter_arguments(params))
    return pf, list(pf.run(events))


def test_same_seed_same_series_other_seed_other_series(synthetic):
    _, a = _run(synthetic, 3, 300)
    _, b = _run(synthetic, 3, 300)
    _, c = _run(synthetic, 4, 300)
    assert [s.pose for s in a] == [s.pose for s in b]
    assert [s.pose for s in a] != [s.pose for s in c]


def test_tracks_the_synthetic_truth(synthetic):
    pf, steps = _run(synthetic, 0)
    estimate = {'stamp': np.array([s.stamp for s in steps]),
                'x': np.array([s.pose[0] for s in steps]),
                'y': np.array([s.pose[1] for s in steps])}
    inside, errors, _ = position_error(estimate, synthetic[2])
    assert inside.all() and np.median(errors) < 0.06 and errors.max() < 0.30
    assert pf.counts['measurement'] == sum(1 for s in steps if s.kind == 'measurement')
    # Every measurement step carries the prior's estimate (the predictive residual's pose).
    assert all(s.prior is not None for s in steps if s.kind == 'measurement')


def test_known_start_and_the_printed_cell():
    pf = ParticleFilter(Grid(), TAGS, seed=1)
    index, pose, probability = pf.estimate()
    assert index == (17, 2, 10)
    assert math.hypot(pose[0] - START[0], pose[1] - START[1]) < 0.01
    assert 0.0 < probability <= 1.0


def test_collapse_guard_and_unknown_ids():
    warnings = []
    pf = ParticleFilter(Grid(), TAGS, outlier_probability=0.0, warn=warnings.append)
    before = pf.x.copy()
    assert pf.measurement(1.0, ((1, 40.0, 0.0, 0.0),)) is None
    assert pf.counts['collapsed'] == 1 and 'skipped' in warnings[-1]
    assert np.array_equal(pf.x, before)
    assert pf.measurement(2.0, ((77, 1.0, 0.0, 0.0),)) is None
    assert pf.counts['unknown_tags'] == 1 and pf.counts['no_known_tag'] == 1
    assert pf.measurement(3.0, seen_from(START, [1, 2])) is not None


def test_resampling_keeps_the_particles_on_the_truth():
    # Global start: uniform particles (about one per 0.15 m and 15 degrees); four exact arrays
    # of three tags, without motion (no particle is ever moved), pick the nearest ones.
    pf = ParticleFilter(Grid(), TAGS, initial_pose='unknown', particles=20000, seed=2,
                        bearing_noise=math.radians(3.0), range_noise=0.1)
    truth = (4.05, 3.05, math.radians(30))
    for n in range(4):
        pf.measurement(float(n), seen_from(truth, [1, 2, 3]))
    _, pose, _ = pf.estimate()
    assert math.hypot(pose[0] - truth[0], pose[1] - truth[1]) < 0.2
    assert abs(math.remainder(pose[2] - truth[2], 2 * math.pi)) < math.radians(10)


@pytest.mark.parametrize('kwargs', [dict(particles=0), dict(particles=2.5),
                                    dict(initial_pose='lost')])
def test_bad_arguments(kwargs):
    with pytest.raises(ValueError):
        ParticleFilter(Grid(), TAGS, **kwargs)
