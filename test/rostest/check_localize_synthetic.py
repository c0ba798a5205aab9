#!/usr/bin/env python3
"""rostest: localize.launch on the shipped synthetic bag, scored against its ground truth.

Two runs, both listened to from their first step: `known` (known start pose) and `global`
(initial_pose unknown). Known start: median position error <= 0.10 m and 95th percentile
<= 0.25 m over every published estimate, and odometry alone clearly worse (it misses both bounds
by a factor of 3 or more). Global mode: within 0.25 m of the truth within the first 10 s, and
from then on held there: every later step within 0.25 m, and the known-start median and p95
bounds over those steps.
"""
import unittest

import numpy as np
import rospy
import rostest

from lab4.localization import trajectory_score as ts
from lab4.localization.grid import Grid
from lab4.msg import PoseEstimate
from localize_run import remove_run_files, wait_until_quiet

MEDIAN_BOUND = 0.10
P95_BOUND = 0.25
CONVERGED = 0.25
CONVERGE_WITHIN = 10.0
RUNS = ('known', 'global')
messages = {run: [] for run in RUNS}


def _listen():
    topic = rospy.get_param('~estimate_topic', 'estimate')
    for run in RUNS:
        rospy.Subscriber('/%s/%s' % (run, topic), PoseEstimate, messages[run].append,
                         queue_size=None)


def _wait(run):
    """The estimates of `run`, once its bag is done."""
    wait_until_quiet(lambda: len(messages[run]), quiet=5.0, limit=100.0)
    return messages[run]


def _estimate(msgs):
    columns = {c: [] for c in ts.ESTIMATE_COLUMNS}
    for m in msgs:
        for c, v in zip(ts.ESTIMATE_COLUMNS, (m.header.stamp.to_sec(), m.i, m.j, m.k, m.x, m.y,
                                              m.theta, m.probability)):
            columns[c].append(v)
    return {c: np.array(v, dtype=float) for c, v in columns.items()}


def _figures(position):
    return 'median %.3f m, p95 %.3f m, max %.3f m' % (
        np.median(position), np.percentile(position, 95), position.max())


class TestLocalizeSynthetic(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.truth = ts.read_columns(rospy.get_param('~truth'), ts.TRUTH_COLUMNS)
        cls.grid = Grid()

    @classmethod
    def tearDownClass(cls):
        for run in RUNS:
            remove_run_files(rospy.get_param('/%s/grid_localization/output' % run))

    def _errors(self, run):
        msgs = _wait(run)
        self.assertTrue(msgs, 'no estimate from the %s run' % run)
        # Every step is published (none lost on the way here), up to the end of the bag (its
        # last second is the robot standing still, with detections to the end).
        self.assertEqual(len(msgs), msgs[-1].step_index)
        self.assertGreater(msgs[-1].header.stamp.to_sec(), self.truth['stamp'][-1] - 1.0)
        estimate = _estimate(msgs)
        errors = ts.errors(estimate, self.truth, self.grid)
        self.assertEqual(int(errors.inside.sum()), len(msgs), 'estimates outside the truth span')
        return estimate, errors.position

    def test_known_start_accuracy(self):
        estimate, position = self._errors('known')
        start = tuple(self.truth[c][0] for c in ('x', 'y', 'theta'))
        odometry = ts.odometry_estimate(rospy.get_param('~bag'), start, estimate['stamp'],
                                        self.grid)
        odometry_position = ts.errors(odometry, self.truth, self.grid).position
        figures = 'known start: %s; odometry alone: %s' % (_figures(position),
                                                          _figures(odometry_position))
        print(figures)
        self.assertLessEqual(np.median(position), MEDIAN_BOUND, figures)
        self.assertLessEqual(np.percentile(position, 95), P95_BOUND, figures)
        # Odometry alone is clearly worse: it misses both bounds by a factor of 3 or more.
        self.assertGreater(np.median(odometry_position), 3 * MEDIAN_BOUND, figures)
        self.assertGreater(np.percentile(odometry_position, 95), 3 * P95_BOUND, figures)

    def test_global_mode_converges_and_stays(self):
        estimate, position = self._errors('global')
        close = np.flatnonzero(position <= CONVERGED)
        self.assertTrue(len(close), 'global mode never came within %.2f m: %s'
                        % (CONVERGED, _figures(position)))
        first = close[0]
        after = position[first:]
        figures = ('global: within %.2f m after %.2f s (step %d); from then on: %s; last %.3f m'
                   % (CONVERGED, estimate['stamp'][first] - self.truth['stamp'][0], first + 1,
                      _figures(after), position[-1]))
        print(figures)
        self.assertLessEqual(estimate['stamp'][first] - self.truth['stamp'][0], CONVERGE_WITHIN,
                             figures)
        self.assertLessEqual(np.median(after), MEDIAN_BOUND, figures)
        self.assertLessEqual(np.percentile(after, 95), P95_BOUND, figures)
        # "Stays there", literally: no step after convergence is farther than 0.25 m.
        self.assertLessEqual(after.max(), CONVERGED, figures)


if __name__ == '__main__':
    rospy.init_node('check_localize_synthetic')
    _listen()
    rostest.rosrun('lab4', 'localize_synthetic_accuracy', TestLocalizeSynthetic)
