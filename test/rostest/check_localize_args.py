#!/usr/bin/env python3
"""rostest: localize.launch cell:=0.2 heading_bins:=18 params:=localize_args.yaml reaches the node."""
import unittest

import rospy
import rostest
from nav_msgs.msg import OccupancyGrid

from lab4.msg import PoseEstimate
from localize_run import remove_run_files, wait_until_quiet


class TestLocalizeArgs(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.grids = []
        cls.msgs = []
        rospy.Subscriber('belief', OccupancyGrid, cls.grids.append, queue_size=None)
        rospy.Subscriber('estimate', PoseEstimate, cls.msgs.append, queue_size=None)
        wait_until_quiet(lambda: len(cls.msgs), quiet=2.0, limit=60.0)

    @classmethod
    def tearDownClass(cls):
        remove_run_files(rospy.get_param('~output'))

    def test_the_grid_is_20_cm_and_18_bins(self):
        self.assertTrue(self.grids)
        info = self.grids[-1].info
        self.assertAlmostEqual(info.resolution, 0.2, places=6)
        self.assertEqual((info.width, info.height), (50, 40))
        self.assertGreater(len(self.msgs), 300)
        self.assertTrue(all(1 <= m.i <= 50 and 1 <= m.j <= 40 and 1 <= m.k <= 18
                            for m in self.msgs))
        self.assertGreater(max(m.k for m in self.msgs), 9)

    def test_the_parameter_file_goes_over_the_config(self):
        self.assertEqual(rospy.get_param('/grid_localization/range_noise'), 0.08)
        self.assertEqual(rospy.get_param('/grid_localization/bearing_noise_deg'), 2.5)
        # What the file does not name keeps config/localize.yaml's value.
        self.assertEqual(rospy.get_param('/grid_localization/translation_noise'), 0.05)
        self.assertEqual(rospy.get_param('/grid_localization/cell'), 0.2)
        self.assertEqual(rospy.get_param('/grid_localization/heading_bins'), 18)


if __name__ == '__main__':
    rospy.init_node('check_localize_args')
    rostest.rosrun('lab4', 'localize_args', TestLocalizeArgs)
