"""`rosrun lab4 benchmark`: the grid filter over a whole bag in-process, timed, beside a particle filter.

Prints per resolution, for the known start and for global mode: wall time in total and per
phase (bag read, motion, measurement, the rest: estimates and bookkeeping), the filter's own
wall and CPU time, steps per second, the states the belief holds (mean and largest, as shares
of the filter's states), peak memory, and the tag reprojection residuals: predictive (each
detection against the estimate before its own update, the honest figure), posterior and
odometry alone. Then the particle filter baseline (lab4.localization.particle_filter) on the
same bag, with the same parameters (seed 0; --seeds N adds its medians over the seeds
0..N-1). Without resolution flags it runs the default resolution (config/localize.yaml) and
5 cm / 5 degrees (72 heading bins).
"""
import os
import resource
import sys
import time

import numpy as np

from lab4.common.command_line import Parser, non_negative_int
from lab4.localization.bag_reader import BagError, read_bag
from lab4.localization.grid import GridError
from lab4.localization.grid_filter import GridFilter, Residuals
from lab4.localization.particle_filter import ParticleFilter
from lab4.localization.settings import (COURSE_DATA_HINT, SettingsError, course_file,
                                        filter_arguments, load_params, make_grid)
from lab4.localization.tag_map import TagMapError, load_tags

FINE = (0.05, 72)
MODES = {'known': ('known',), 'unknown': ('unknown',), 'both': ('known', 'unknown')}
PARTICLES = 2000


def peak_memory_mb():
    """Peak resident memory of this process so far (ru_maxrss is in KiB on Linux)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def run_once(stream, tags, params, initial_pose, particles=0, seed=0):
    """Run the grid filter (or with `particles`, the particle filter of `seed`) over `stream`; a
    dict of figures."""
    grid = make_grid(params)
    wall, cpu = time.perf_counter(), time.process_time()
    arguments = dict(filter_arguments(params), initial_pose=initial_pose)
    if particles:
        localizer = ParticleFilter(grid, tags, particles=particles, seed=seed, **arguments)
    else:
        localizer = GridFilter(grid, tags, **arguments)
    residuals = Residuals(tags)
    for step in localizer.run(stream.events):
        residuals.add(step)
    return dict(grid=grid, localizer=localizer, counts=localizer.counts,
                seconds=localizer.seconds, run=time.perf_counter() - wall,
                cpu=time.process_time() - cpu, residuals=residuals.summary(),
                memory=peak_memory_mb())


def report(figures, read_seconds, indent='  '):
    """The figures of one run as lines."""
    f, c, s = figures['localizer'], figures['counts'], figures['seconds']
    total = read_seconds + figures['run']
    other = figures['run'] - s['motion'] - s['measurement']
    (fm, fp), (pm, pp), (om, op) = figures['residuals']
    lines = [
        'wall %.2f s total: read %.2f, motion %.2f, measurement %.2f, other %.2f (filter %.2f s, '
        'cpu %.2f s)' % (total, read_seconds, s['motion'], s['measurement'], other,
                         figures['run'], figures['cpu']),
        'steps %d (%d motion, %d measurement): %.0f steps/s'
        % (c['steps'], c['motion'], c['measurement'], c['steps'] / figures['run'])]
    if isinstance(f, GridFilter):
        lines.append('states held: mean %.0f, largest %d (%.4f %% and %.3f %% of the '
                     "filter's %d); %d measurements over the whole grid"
                     % (f.belief_mean, f.largest_belief, 100.0 * f.belief_mean / f.states.size,
                        100.0 * f.largest_belief / f.states.size, f.states.size,
                        c['dense_updates']))
    lines += [
        'peak memory %.0f MB (max RSS so far)' % figures['memory'],
        'tag reprojection residual: predictive (prior) median %.3f m p95 %.3f m; posterior '
        'median %.3f m p95 %.3f m; odometry alone median %.3f m p95 %.3f m (%d detections, %d '
        'unknown ids, %d collapsed)'
        % (pm, pp, fm, fp, om, op, c['detections'], c['unknown_tags'], c['collapsed'])]
    return '\n'.join(indent + line for line in lines)


def main(argv=None):
    parser = Parser(prog='benchmark', description=__doc__.splitlines()[0])
    parser.add_argument('--bag', default=course_file('lab4.bag'))
    parser.add_argument('--tags', default=course_file('tag_groundtruth.csv'))
    parser.add_argument('--params', help='a parameter file over config/localize.yaml')
    parser.add_argument('--cell', type=float, help='cell size (m); default: config and 0.05')
    parser.add_argument('--heading-bins', type=int, help='heading bins; default: config and 72')
    parser.add_argument('--initial-pose', choices=sorted(MODES), default='both')
    parser.add_argument('--particles', type=non_negative_int, default=PARTICLES,
                        help='particle filter baseline size, 0 = none (default %(default)s)')
    parser.add_argument('--seeds', type=non_negative_int, default=1,
                        help='also the particle filter\'s medians over the seeds 0..N-1 '
                             '(default %(default)s: seed 0 alone)')
    args = parser.parse_args(argv)
    try:
        defaults = load_params(args.params)
        if args.cell is None and args.heading_bins is None:
            resolutions = [(defaults['cell'], defaults['heading_bins']), FINE]
        else:
            # `is None`, not `or`: an explicit 0 is bad input for Grid to reject.
            pick = lambda given, name: defaults[name] if given is None else given
            resolutions = [(pick(args.cell, 'cell'), pick(args.heading_bins, 'heading_bins'))]
        tags = load_tags(args.tags)
        started = time.perf_counter()
        stream = read_bag(args.bag, defaults['odom_topic'], defaults['tag_topic'])
        read_seconds = time.perf_counter() - started
        load = ' '.join('%.2f' % v for v in os.getloadavg())
        print('%s; load average %s' % (stream.summary(), load))
        for cell, bins in resolutions:
            params = dict(defaults, cell=cell, heading_bins=bins)
            grid = make_grid(params)
            print('resolution %g m / %g deg: %d x %d x %d = %d states (the filter adds a %g m '
                  'margin)' % (grid.cell, 360.0 / grid.nk, grid.nx, grid.ny, grid.nk, grid.size,
                               params['margin']), flush=True)
            for mode in MODES[args.initial_pose]:
                print('  %s:' % ('known start' if mode == 'known' else 'global mode'))
                print(report(run_once(stream, tags, params, mode), read_seconds, '    '),
                      flush=True)
        if args.particles:
            print('particle filter, %d particles (seed 0), known start, same parameters:'
                  % args.particles)
            params = dict(defaults, cell=resolutions[0][0], heading_bins=resolutions[0][1])
            print(report(run_once(stream, tags, params, 'known', args.particles), read_seconds),
                  flush=True)
            if args.seeds > 1:
                runs = [run_once(stream, tags, params, 'known', args.particles, seed)
                        for seed in range(args.seeds)]
                median = lambda values: float(np.median(values))
                (fm, fp), (pm, pp) = [[median([r['residuals'][kind][n] for r in runs])
                                       for n in (0, 1)] for kind in (0, 1)]
                print('  over the seeds 0..%d (medians): filter %.2f s; predictive median %.3f m '
                      'p95 %.3f m, posterior median %.3f m p95 %.3f m'
                      % (args.seeds - 1, median([r['run'] for r in runs]), pm, pp, fm, fp),
                      flush=True)
    except (BagError, TagMapError, GridError, SettingsError, ValueError) as err:
        defaulted = [name for name in ('bag', 'tags') if getattr(args, name) ==
                     parser.get_default(name) and not os.path.exists(getattr(args, name))]
        print('error: %s%s' % (err, COURSE_DATA_HINT if defaulted else ''), file=sys.stderr)
        return 2
    return 0
