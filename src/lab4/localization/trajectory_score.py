"""Score a trajectory CSV against a ground-truth CSV (the synthetic bag's), and odometry alone.

The truth is interpolated at the estimate's stamps (linearly; heading along the shorter way).
Figures: median, 95th percentile (numpy's linear interpolation) and max position error (m), median
absolute heading error (degrees), and the share of steps whose estimated cell (the CSV's 1-based
i, j) is the true cell, and is it or one of its 8 neighbours on the grid.
"""
import argparse
import csv
import math
import os
import sys
from collections import namedtuple

import numpy as np

from lab4.common.command_files import check_files, file_problem
from lab4.common.interruption import command
from lab4.common.pose2d import compose, wrap
from lab4.localization.bag_reader import DEFAULT_TOPICS, BagError, OdomEvent, read_bag
from lab4.localization.grid import AREA, Grid, GridError
from lab4.localization.localizer import START_DEG
from lab4.localization.trajectory_log import HEADER

ESTIMATE_COLUMNS = tuple(HEADER.split(','))
TRUTH_COLUMNS = ('stamp', 'x', 'y', 'theta')

Score = namedtuple('Score', 'steps outside median p95 max heading_median_deg cell '
                             'cell_or_neighbour')


class ScoreError(Exception):
    """Input that cannot be scored; the message is one line meant for the user."""


def read_columns(path, columns):
    """Read a CSV whose header holds `columns` into a dict of float arrays, sorted by stamp."""
    problem = file_problem(path)
    if problem:
        raise ScoreError('%s: %s' % (path, problem) if os.path.exists(path) else 'file not found: %s' % path)
    try:
        with open(path, newline='') as f:
            reader = csv.reader(f)
            header = [h.strip() for h in next(reader, [])]
            missing = [c for c in columns if c not in header]
            if missing:
                raise ScoreError('%s: header %r has no column %s (expected %s)'
                                 % (path, ','.join(header), ', '.join(missing), ','.join(columns)))
            index = [header.index(c) for c in columns]
            rows = []
            for line_no, row in enumerate(reader, start=2):
                if not ''.join(row).strip():
                    continue
                try:
                    rows.append([float(row[n]) for n in index])
                except (ValueError, IndexError):
                    raise ScoreError('%s line %d: expected numbers in %s, got %r'
                                     % (path, line_no, ','.join(columns), ','.join(row)))
    except UnicodeDecodeError:
        raise ScoreError('%s is not a text CSV file' % path)
    if not rows:
        raise ScoreError('%s has no data rows' % path)
    table = np.array(rows)
    if not np.all(np.isfinite(table)):
        raise ScoreError('%s holds non-finite values' % path)
    table = table[np.argsort(table[:, 0], kind='stable')]
    return {c: table[:, n] for n, c in enumerate(columns)}


def pose_at(track, stamps):
    """(x, y, theta) of `track` (dict with stamp, x, y, theta) interpolated at `stamps`."""
    t = track['stamp']
    theta = np.interp(stamps, t, np.unwrap(track['theta']))
    return np.interp(stamps, t, track['x']), np.interp(stamps, t, track['y']), wrap(theta)


Errors = namedtuple('Errors', 'inside position heading_deg same near')


def position_error(estimate, truth):
    """(mask of the estimates within the truth's time span, their distance in m to the truth
    interpolated at their stamps, that truth pose (x, y, theta))."""
    stamps = estimate['stamp']
    inside = (stamps >= truth['stamp'][0]) & (stamps <= truth['stamp'][-1])
    x, y, theta = pose_at(truth, stamps[inside])
    return inside, np.hypot(estimate['x'][inside] - x, estimate['y'][inside] - y), (x, y, theta)


def errors(estimate, truth, grid):
    """Per-step errors of `estimate` (ESTIMATE_COLUMNS) against `truth` (TRUTH_COLUMNS) on `grid`.

    Only the steps within the truth's time span (mask `inside`) are compared: position error (m),
    absolute heading error (degrees), whether the cell is the true one (`same`) and whether it
    is that or a neighbour (`near`).
    """
    inside, position, (x, y, theta) = position_error(estimate, truth)
    if not inside.any():
        stamps = estimate['stamp']
        raise ScoreError('no estimate stamp (%.3f..%.3f) falls within the truth stamps (%.3f..%.3f)'
                         % (stamps[0], stamps[-1], truth['stamp'][0], truth['stamp'][-1]))
    heading = np.degrees(np.abs(wrap(estimate['theta'][inside] - theta)))
    ti, tj, _ = grid.clipped_index(x, y, theta)
    di = np.abs(estimate['i'][inside] - 1 - ti)
    dj = np.abs(estimate['j'][inside] - 1 - tj)
    return Errors(inside, position, heading, (di == 0) & (dj == 0), (di <= 1) & (dj <= 1))


def score(estimate, truth, grid):
    """The Score (summary figures) of `estimate` against `truth`; see errors()."""
    e = errors(estimate, truth, grid)
    return Score(int(e.inside.sum()), int((~e.inside).sum()), float(np.median(e.position)),
                 float(np.percentile(e.position, 95)), float(e.position.max()),
                 float(np.median(e.heading_deg)), 100.0 * float(e.same.mean()),
                 100.0 * float(e.near.mean()))


# seconds: from `since` (the first detection after a kidnap) to the first step from which on the
# estimate stays within the tolerance of the truth (None if it never settles before `until`);
# worst: the largest error from then on (m); steps: the steps scored from `since` to `until`.
Recovered = namedtuple('Recovered', 'seconds worst steps')


def recovery(stamps, error, since, until=math.inf, tolerance=0.3):
    """Recovered: how long after `since` the per-step `error` (m, at `stamps`) falls within
    `tolerance` for good (up to `until`)."""
    stamps, error = np.asarray(stamps), np.asarray(error)
    span = (stamps >= since) & (stamps < until)
    stamps, error = stamps[span], error[span]
    bad = np.flatnonzero(error > tolerance)
    settled = bad[-1] + 1 if len(bad) else 0
    if settled == len(stamps):
        return Recovered(None, None, len(stamps))
    return Recovered(float(stamps[settled] - since), float(error[settled:].max()), len(stamps))


def format_score(s):
    """The one-line report."""
    return ('median=%.3f p95=%.3f max=%.3f heading_median_deg=%.1f cell=%.1f%% '
            'cell_or_neighbour=%.1f%%'
            % (s.median, s.p95, s.max, s.heading_median_deg, s.cell, s.cell_or_neighbour))


def odometry_poses(events):
    """The OdomEvents among bag events as an (n, 4) array: stamp, x, y, yaw (odom frame)."""
    return np.array([tuple(e) for e in events if isinstance(e, OdomEvent)],
                    dtype=float).reshape(-1, 4)


def odometry_track(odom, start):
    """The odometry poses `odom` (odometry_poses) composed with the world start pose: a track
    (dict with stamp, x, y, theta) for pose_at."""
    x, y, theta = compose(start, odom[:, 1:].T)
    return {'stamp': odom[:, 0], 'x': x, 'y': y, 'theta': theta}


def usable_odometry(events, bag_path):
    """odometry_poses of the events of the bag at `bag_path`; ScoreError when there is none."""
    odom = odometry_poses(events)
    if len(odom) == 0:
        raise ScoreError('%s has no odometry' % bag_path)
    return odom


def bag_odometry(bag_path, odom_topic=DEFAULT_TOPICS['odom_topic']):
    """usable_odometry of the bag at `bag_path` (its detections are not needed); ScoreError when
    it cannot be read or has no usable odometry."""
    try:
        events = read_bag(bag_path, odom_topic, tag_topic=None).events
    except BagError as err:
        raise ScoreError(str(err))
    return usable_odometry(events, bag_path)


def odometry_estimate(bag_path, start, stamps, grid):
    """odometry_cells of the bag at `bag_path`'s odometry."""
    return odometry_cells(bag_odometry(bag_path), start, stamps, grid)


def odometry_cells(odom, start, stamps, grid):
    """Odometry alone as an estimate: the odom poses `odom` (odometry_poses) composed with the
    start pose.

    Interpolated at `stamps` (the estimate's), with cells from `grid` and probability 1.
    """
    x, y, theta = pose_at(odometry_track(odom, start), stamps)
    i, j, k = Grid.one_based(*grid.clipped_index(x, y, theta))
    return {'stamp': stamps, 'i': i, 'j': j, 'k': k, 'x': x, 'y': y, 'theta': theta,
            'probability': np.ones(len(stamps))}


@command
def main(argv=None):
    parser = argparse.ArgumentParser(
        prog='score_trajectory',
        description='Compare a trajectory CSV (stamp,i,j,k,x,y,theta,probability) with a truth CSV '
                    '(stamp,x,y,theta) at the estimate\'s stamps; print one line of figures.')
    parser.add_argument('estimate', help='trajectory CSV of the filter (the node\'s output:=)')
    parser.add_argument('truth', help='ground-truth CSV (e.g. data/synthetic_truth.csv)')
    parser.add_argument('--cell', type=float, default=0.1, help='grid cell size, m (%(default)s)')
    parser.add_argument('--extent', type=float, nargs=4, default=AREA,
                        metavar=('X_MIN', 'X_MAX', 'Y_MIN', 'Y_MAX'), help='grid extent, m')
    parser.add_argument('--odometry', metavar='BAG',
                        help='also score odometry alone from BAG, on a second line')
    parser.add_argument('--start', type=float, nargs=3, default=START_DEG,
                        metavar=('X', 'Y', 'DEG'), help='start pose for --odometry')
    args = parser.parse_args(argv)
    check_files(reads=[('estimate', args.estimate), ('truth', args.truth), ('--odometry', args.odometry)])
    try:
        try:
            grid = Grid(*args.extent, cell=args.cell)
        except GridError as err:
            raise ScoreError(str(err))
        estimate = read_columns(args.estimate, ESTIMATE_COLUMNS)
        truth = read_columns(args.truth, TRUTH_COLUMNS)
        result = score(estimate, truth, grid)
        lines = [format_score(result)]
        if args.odometry:
            start = (args.start[0], args.start[1], math.radians(args.start[2]))
            odometry = odometry_estimate(args.odometry, start, estimate['stamp'], grid)
            lines.append('odometry alone: ' + format_score(score(odometry, truth, grid)))
    except ScoreError as err:
        print('error: %s' % err, file=sys.stderr)
        return 2
    print('\n'.join(lines))
    print('scored %d steps%s' % (result.steps, ' (%d outside the truth\'s time span skipped)'
                                 % result.outside if result.outside else ''), file=sys.stderr)
    return 0
