"""`rosrun lab4 benchmark`: the grid filter over a whole bag in-process, timed.

Prints per resolution: wall time in total and per phase (bag read, motion, measurement, the rest:
estimates and bookkeeping), CPU time, steps per second, peak memory, and the tag reprojection
residual of the filter's estimates and of odometry alone. Without resolution flags it runs the
default resolution (config/localize.yaml) and 5 cm / 5 degrees (72 heading bins).
"""
import argparse
import os
import resource
import sys
import time

from lab4.common.paths import package_path
from lab4.localization.bag_reader import BagError, read_bag
from lab4.localization.grid import GridError
from lab4.localization.grid_filter import GridFilter, Residuals
from lab4.localization.settings import SettingsError, filter_arguments, load_defaults, make_grid
from lab4.localization.tag_map import TagMapError, load_tags

FINE = (0.05, 72)


def _default(name):
    """data/NAME in the package, else $LAB4_DATA_DIR/NAME, else the package path (which then
    fails with a clear error)."""
    own = package_path('data', name)
    course = os.path.join(os.environ.get('LAB4_DATA_DIR', ''), name)
    return own if os.path.exists(own) or not os.path.exists(course) else course


def peak_memory_mb():
    """Peak resident memory of this process so far (ru_maxrss is in KiB on Linux)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def run_once(stream, tags, params, initial_pose):
    """Run the filter over `stream`; return a dict of figures."""
    grid = make_grid(params)
    wall, cpu = time.perf_counter(), time.process_time()
    localizer = GridFilter(grid, tags, initial_pose=initial_pose, **filter_arguments(params))
    residuals = Residuals(tags)
    for step in localizer.run(stream.events):
        residuals.add(step)
    return dict(grid=grid, counts=localizer.counts, seconds=localizer.seconds,
                run=time.perf_counter() - wall, cpu=time.process_time() - cpu,
                residuals=residuals.summary(), memory=peak_memory_mb())


def report(figures, read_seconds):
    g, c, s = figures['grid'], figures['counts'], figures['seconds']
    total = read_seconds + figures['run']
    other = figures['run'] - s['motion'] - s['measurement']
    (fm, fp), (pm, pp), (om, op) = figures['residuals']
    return '\n'.join([
        'resolution %g m / %g deg: %d x %d x %d = %d states'
        % (g.cell, 360.0 / g.nk, g.nx, g.ny, g.nk, g.size),
        '  wall %.2f s total: read %.2f, motion %.2f, measurement %.2f, other %.2f '
        '(filter cpu %.2f s)' % (total, read_seconds, s['motion'], s['measurement'], other,
                                 figures['cpu']),
        '  steps %d (%d motion, %d measurement): %.0f steps/s'
        % (c['steps'], c['motion'], c['measurement'], c['steps'] / figures['run']),
        '  peak memory %.0f MB (max RSS so far)' % figures['memory'],
        '  tag reprojection residual: predictive (prior) median %.3f m p95 %.3f m; posterior '
        'median %.3f m p95 %.3f m; odometry alone median %.3f m p95 %.3f m (%d detections, '
        '%d unknown ids, %d collapsed)'
        % (pm, pp, fm, fp, om, op, c['detections'], c['unknown_tags'], c['collapsed'])])


def main(argv=None):
    parser = argparse.ArgumentParser(prog='benchmark', description=__doc__.splitlines()[0])
    parser.add_argument('--bag', default=_default('lab4.bag'))
    parser.add_argument('--tags', default=_default('tag_groundtruth.csv'))
    parser.add_argument('--cell', type=float, help='cell size (m); default: config and 0.05')
    parser.add_argument('--heading-bins', type=int, help='heading bins; default: config and 72')
    parser.add_argument('--initial-pose', choices=('known', 'unknown'), default='known')
    args = parser.parse_args(argv)
    defaults = load_defaults()
    if args.cell is None and args.heading_bins is None:
        resolutions = [(defaults['cell'], defaults['heading_bins']), FINE]
    else:
        # `is None`, not `or`: an explicit 0 is bad input for Grid to reject, not "the default".
        pick = lambda given, name: defaults[name] if given is None else given
        resolutions = [(pick(args.cell, 'cell'), pick(args.heading_bins, 'heading_bins'))]
    try:
        tags = load_tags(args.tags)
        started = time.perf_counter()
        stream = read_bag(args.bag, defaults['odom_topic'], defaults['tag_topic'])
        read_seconds = time.perf_counter() - started
        load = ' '.join('%.2f' % v for v in os.getloadavg())
        print('%s; initial pose %s; load average %s' % (stream.summary(), args.initial_pose, load))
        for cell, bins in resolutions:
            params = dict(defaults, cell=cell, heading_bins=bins)
            print(report(run_once(stream, tags, params, args.initial_pose), read_seconds),
                  flush=True)
    except (BagError, TagMapError, GridError, SettingsError, ValueError) as err:
        defaulted = [name for name in ('bag', 'tags') if getattr(args, name) ==
                     parser.get_default(name) and not os.path.exists(getattr(args, name))]
        hint = (' (the course data: put lab4.bag and tag_groundtruth.csv in data/ or set '
                'LAB4_DATA_DIR to their folder, or pass --bag and --tags)' if defaulted else '')
        print('error: %s%s' % (err, hint), file=sys.stderr)
        return 2
    return 0
