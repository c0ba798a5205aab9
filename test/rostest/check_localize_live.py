#!/usr/bin/env python3
"""rostest: grid_localization on live topics (localize.launch source:=topics play:=true, the
shipped synthetic bag played at 10x) against the same filter run in-process over the same bag as
bag mode reads it: the same steps (kinds, stamps, cells) and poses within 1 cm; amcl_pose is
every step's estimate with the belief's covariance; every tf map -> odom composed with the
odometry of its step is that step's estimate.

Under /use_sim_time the clock stops with the bag, so this checker waits in wall time."""
import math
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped
from tf2_msgs.msg import TFMessage

from lab4.localization.bag_reader import OdomEvent, read_bag, yaw_from_quaternion
from lab4.localization.filter_runs import build
from lab4.localization.settings import load_params
from lab4.localization.tag_map import load_tags
from lab4.msg import PoseEstimate
from lab4.nodes.localization_display import map_to_odom
from localize_run import remove_run_files, wait_until_quiet

CM = 0.01


def _yaw(q):
    return yaw_from_quaternion(q.x, q.y, q.z, q.w)


def _angle(a, b):
    return abs(math.remainder(a - b, 2.0 * math.pi))


class Recorder(object):

    def __init__(self):
        self.amcl, self.tf, self.estimates = [], [], []
        rospy.Subscriber('amcl_pose', PoseWithCovarianceStamped, self.amcl.append,
                         queue_size=None)
        rospy.Subscriber('/tf', TFMessage, self._tf, queue_size=None)
        # Last: the node plays the bag once `estimate` has a subscriber.
        rospy.Subscriber('estimate', PoseEstimate, self.estimates.append, queue_size=None)

    def _tf(self, msg):
        self.tf.extend(t for t in msg.transforms if t.header.frame_id == 'map')


class TestLocalizeLive(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.rec = Recorder()
        wait_until_quiet(lambda: len(cls.rec.estimates), quiet=3.0, limit=80.0, wall=True)
        # Bag mode's series: the filter in-process over the bag's events in stamp order.
        localizer = build(load_params(), load_tags(rospy.get_param('~tags')))
        cls.steps, cls.covariances, cls.map_odom = [], [], []
        for event in read_bag(rospy.get_param('~bag')).events:
            step = localizer.feed(event)
            if step is not None:
                cls.steps.append(step)
                cls.covariances.append(localizer.covariance())
            if isinstance(event, OdomEvent):
                # What map -> odom must be after this odometry message: it composes with the
                # odometry to the estimate now.
                cls.map_odom.append((event.stamp, map_to_odom(localizer.estimate()[1],
                                                              (event.x, event.y, event.yaw))))

    @classmethod
    def tearDownClass(cls):
        remove_run_files(rospy.get_param('/grid_localization/output'))

    def test_the_live_series_is_the_bag_series(self):
        live, steps = self.rec.estimates, self.steps
        self.assertEqual(len(live), len(steps), 'live %d steps, bag mode %d' % (len(live),
                                                                              len(steps)))
        worst = 0.0
        for n, (m, s) in enumerate(zip(live, steps)):
            where = 'step %d at %.3f' % (n + 1, s.stamp)
            self.assertEqual(m.step, s.kind, where)
            self.assertEqual(m.step_index, n + 1, where)
            self.assertAlmostEqual(m.header.stamp.to_sec(), s.stamp, places=6, msg=where)
            self.assertEqual((m.i, m.j, m.k), s.index, where)
            error = math.hypot(m.x - s.pose[0], m.y - s.pose[1])
            worst = max(worst, error)
            self.assertLess(error, CM, where)
            self.assertLess(_angle(m.theta, s.pose[2]), math.radians(0.5), where)
        print('live against bag mode: %d steps, largest distance %.2g m' % (len(live), worst))

    def test_amcl_pose_is_every_estimate_with_the_belief_covariance(self):
        amcl = self.rec.amcl
        self.assertEqual(len(amcl), len(self.steps))
        for m, s, planar in zip(amcl, self.steps, self.covariances):
            self.assertEqual(m.header.frame_id, 'map')
            self.assertAlmostEqual(m.header.stamp.to_sec(), s.stamp, places=6)
            p = m.pose.pose.position
            self.assertLess(math.hypot(p.x - s.pose[0], p.y - s.pose[1]), CM)
            self.assertLess(_angle(_yaw(m.pose.pose.orientation), s.pose[2]), math.radians(0.5))
            full = np.array(m.pose.covariance).reshape(6, 6)
            self.assertTrue(np.array_equal(full, full.T))
            block = full[np.ix_([0, 1, 5], [0, 1, 5])]
            self.assertGreater(np.linalg.eigvalsh(block).min(), 0.0)
            np.testing.assert_allclose(block, planar, rtol=1e-3, atol=1e-9)
            self.assertFalse(full[2:5].any() or full[:, 2:5].any())

    def test_map_to_odom_times_odometry_is_the_estimate(self):
        # One map -> odom per odometry message, stamped reorder_delay + transform_tolerance
        # (0.5 + 0.1 s) after it: composed with that message's odometry it is the estimate.
        tf = {round(t.header.stamp.to_sec() - 0.6, 6): t for t in self.rec.tf}
        self.assertEqual(len(tf), len(self.rec.tf), 'a stamp sent twice')
        self.assertEqual(len(tf), len(self.map_odom))
        for stamp, expected in self.map_odom:
            t = tf.get(round(stamp, 6))
            self.assertIsNotNone(t, 'no map -> odom for the odometry of %.6f' % stamp)
            self.assertEqual(t.child_frame_id, 'odom')
            x, y = t.transform.translation.x, t.transform.translation.y
            self.assertLess(math.hypot(x - expected[0], y - expected[1]), CM, stamp)
            self.assertLess(_angle(_yaw(t.transform.rotation), expected[2]), math.radians(0.5))


if __name__ == '__main__':
    rospy.init_node('check_localize_live')
    rostest.rosrun('lab4', 'localize_live_series', TestLocalizeLive)
