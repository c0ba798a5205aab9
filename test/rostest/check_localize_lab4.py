#!/usr/bin/env python3
"""rostest: grid_localization over lab4.bag publishes one estimate per step, matching its CSV."""
import math
import unittest

import rospy
import rostest

from lab4.localization.trajectory_log import read_trajectory
from lab4.msg import PoseEstimate
from localize_run import remove_run_files, wait_until_quiet


class TestLocalizeLab4(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.msgs = []
        rospy.Subscriber('estimate', PoseEstimate, cls.msgs.append, queue_size=None)
        wait_until_quiet(lambda: len(cls.msgs), quiet=2.0, limit=60.0)
        cls.rows = read_trajectory(rospy.get_param('~output'))

    @classmethod
    def tearDownClass(cls):
        remove_run_files(rospy.get_param('~output'))

    def test_one_estimate_per_step(self):
        self.assertGreater(len(self.msgs), 610)
        self.assertEqual([m.step_index for m in self.msgs], list(range(1, len(self.msgs) + 1)))
        kinds = [m.step for m in self.msgs]
        self.assertEqual(set(kinds), {'motion', 'measurement'})
        # lab4.bag has 610 non-empty detection arrays, all of mapped tags.
        self.assertEqual(kinds.count('measurement'), 610)
        stamps = [m.header.stamp.to_sec() for m in self.msgs]
        self.assertEqual(stamps, sorted(stamps))

    def test_csv_holds_the_published_series(self):
        self.assertEqual(len(self.rows), len(self.msgs))
        for row, m in zip(self.rows, self.msgs):
            self.assertEqual((row['i'], row['j'], row['k']), (m.i, m.j, m.k))
            self.assertAlmostEqual(row['x'], m.x, places=3)
            self.assertAlmostEqual(row['y'], m.y, places=3)
            self.assertAlmostEqual(row['theta'], m.theta, places=4)
            self.assertAlmostEqual(row['stamp'], m.header.stamp.to_sec(), places=3)

    def test_estimates_start_at_the_start_and_stay_plausible(self):
        first = self.msgs[0]
        self.assertIn(first.i, (16, 17, 18))
        self.assertIn(first.j, (1, 2, 3))
        self.assertEqual(first.k, 10)
        for a, b in zip(self.msgs, self.msgs[1:]):
            self.assertLess(math.hypot(b.x - a.x, b.y - a.y), 1.0)
        for m in self.msgs:
            self.assertTrue(0.0 < m.probability <= 1.0)
            self.assertTrue(1 <= m.i <= 100 and 1 <= m.j <= 80 and 1 <= m.k <= 36)
            self.assertEqual(m.header.frame_id, 'map')


if __name__ == '__main__':
    rospy.init_node('check_localize_lab4')
    rostest.rosrun('lab4', 'localize_lab4_series', TestLocalizeLab4)
