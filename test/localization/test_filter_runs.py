import os

import pytest

from lab4.common.command_line import Parser
from lab4.common.paths import PKG_DIR
from lab4.localization.bag_reader import read_bag
from lab4.localization.filter_runs import FINE, PARTICLES, add_arguments, build, resolutions, run
from lab4.localization.grid_filter import GridFilter
from lab4.localization.particle_filter import ParticleFilter
from lab4.localization.settings import load_defaults
from lab4.localization.tag_map import load_tags

DATA = os.path.join(PKG_DIR, 'data')


def test_resolutions():
    params = load_defaults()
    assert resolutions(params) == [(0.1, 36), FINE]
    assert resolutions(dict(params, cell=0.05, heading_bins=72)) == [FINE]
    assert resolutions(params, cell=0.2) == [(0.2, 36)]
    assert resolutions(params, heading_bins=18) == [(0.1, 18)]
    assert resolutions(params, 0.25, 12) == [(0.25, 12)]


def test_the_flags():
    parser = Parser(prog='t')
    add_arguments(parser)
    args = parser.parse_args([])
    assert (args.cell, args.heading_bins, args.particles, args.seeds) == (None, None, PARTICLES, 1)
    args = parser.parse_args(['--cell', '0.2', '--heading-bins', '18', '--particles', '0'])
    assert (args.cell, args.heading_bins, args.particles) == (0.2, 18, 0)


def test_build_and_run():
    params = dict(load_defaults(), cell=0.25, heading_bins=12)
    tags = load_tags(os.path.join(DATA, 'synthetic_tags.csv'))
    assert isinstance(build(params, tags), GridFilter)
    particles = build(params, tags, 'unknown', particles=50, seed=3)
    assert isinstance(particles, ParticleFilter) and len(particles.x) == 50
    events = read_bag(os.path.join(DATA, 'synthetic.bag')).events[:400]
    first = run(events, tags, params)
    assert first.steps and first.localizer.counts['steps'] == len(first.steps)
    assert len(first.residuals.predictive) == first.localizer.counts['detections']
    again = run(events, tags, params)
    assert [s.pose for s in again.steps] == [s.pose for s in first.steps]
    with pytest.raises(ValueError, match='initial_pose'):
        build(params, tags, 'somewhere')
