#!/usr/bin/env python3
"""rostest: initialpose and global_localization (amcl's) re-seed and reset grid_localization's
belief, in bag mode while the bag is read and on live topics before a rosbag play; every
figure against the shipped synthetic bag's truth (data/synthetic_truth.csv).

- bag: global_localization mid-run makes the belief uniform (amcl_pose's covariance that of the
  whole area) and the filter finds the robot again; then an initialpose 4 m from the truth
  moves the belief there, and detections bring it back.
- seeded: started from (4, 4) instead of the true start; an initialpose of the true start with
  the known start's spread, sent before the play, makes its run the known-start run: the same
  steps as bag mode's from the true start, poses within 1 cm (from (4, 4) the filter would
  have to find the robot through the belief's floor, another series).
- wrong: mid-play, an initialpose 0.5 m and 20 deg from the truth with rviz's spread (0.5 m,
  15 deg): detections bring the estimate within 0.3 m of the truth within 5 s of the first
  detection after it, and it stays there.
- global: started from (6, 5); global_localization before the play: within 0.25 m within 10 s
  of the first detection, and from then on.
"""
import math
import subprocess
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped
from std_srvs.srv import Empty

from lab4.localization import trajectory_score as ts
from lab4.localization.bag_reader import TagEvent, read_bag, yaw_from_quaternion
from lab4.localization.filter_runs import build, run
from lab4.localization.settings import load_params
from lab4.localization.tag_map import load_tags
from lab4.msg import PoseEstimate
from lab4.nodes.geometry import covariance_6x6, planar_pose
from localize_run import remove_run_files, wait_until_quiet

NODES = ('bag', 'seeded', 'wrong', 'global')
TRUE_START = (1.65, 0.15, math.radians(90.0))
# How far off the wrong initialpose is: (0.4, 0.3) m, 20 deg.
WRONG_BY = (0.4, 0.3, math.radians(20.0))
RVIZ_COVARIANCE = np.diag([0.25, 0.25, math.radians(15.0) ** 2])
UNIFORM = np.diag([100.0 / 12, 64.0 / 12, (2 * math.pi) ** 2 / 12])


def _pose(msg):
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    return p.x, p.y, yaw_from_quaternion(q.x, q.y, q.z, q.w)


def _planar(msg):
    return np.array(msg.pose.covariance).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]


class Node(object):
    """What one grid_localization publishes, and how to send it requests."""

    def __init__(self, ns):
        self.ns = ns
        self.estimates, self.amcl = [], []
        rospy.Subscriber('/%s/amcl_pose' % ns, PoseWithCovarianceStamped, self.amcl.append,
                         queue_size=None)
        rospy.Subscriber('/%s/estimate' % ns, PoseEstimate, self.estimates.append,
                         queue_size=None)
        self.initialpose = rospy.Publisher('/%s/initialpose' % ns, PoseWithCovarianceStamped,
                                           queue_size=1)

    def send_initialpose(self, pose, covariance):
        """Publish an initialpose (frame map, as rviz does) and return the amcl_pose that the
        node publishes once it has re-seeded."""
        deadline = rospy.get_time() + 20.0
        while not self.initialpose.get_num_connections() and rospy.get_time() < deadline:
            rospy.sleep(0.05)
        before = len(self.amcl)
        msg = PoseWithCovarianceStamped()
        msg.header.frame_id = 'map'
        msg.header.stamp = rospy.Time.now()
        msg.pose.pose = planar_pose(*pose)
        msg.pose.covariance = covariance_6x6(covariance)
        self.initialpose.publish(msg)
        return self._next_amcl(before, lambda m: math.hypot(_pose(m)[0] - pose[0],
                                                            _pose(m)[1] - pose[1]) < 0.05)

    def global_localization(self):
        """Call the service; the amcl_pose published once the belief was reset."""
        name = '/%s/global_localization' % self.ns
        rospy.wait_for_service(name, 20.0)
        before = len(self.amcl)
        rospy.ServiceProxy(name, Empty)()
        return self._next_amcl(before, lambda m: _planar(m)[0, 0] > 1.0)

    def _next_amcl(self, before, test, limit=10.0):
        deadline = rospy.get_time() + limit
        while rospy.get_time() < deadline:
            for m in self.amcl[before:]:
                if test(m):
                    return m
            rospy.sleep(0.02)
        return None

    def errors(self, truth, since=None):
        """(stamps, position errors) of the estimates (after stamp `since`)."""
        msgs = [m for m in self.estimates if since is None or m.header.stamp.to_sec() > since]
        estimate = {'stamp': np.array([m.header.stamp.to_sec() for m in msgs]),
                    'x': np.array([m.x for m in msgs]), 'y': np.array([m.y for m in msgs])}
        inside, position, _ = ts.position_error(estimate, truth)
        return estimate['stamp'][inside], position, [m.step for m in msgs]


def _within(stamps, errors, bound, since):
    """The stamp from which every error is within `bound` (after `since`), or None."""
    outside = np.flatnonzero((errors > bound) | (stamps < since))
    first = outside[-1] + 1 if len(outside) else 0
    return stamps[first] if first < len(stamps) else None


class TestLocalizeRequests(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.truth = ts.read_columns(rospy.get_param('~truth'), ts.TRUTH_COLUMNS)
        events = read_bag(rospy.get_param('~bag')).events
        cls.detections = np.array([e.stamp for e in events if isinstance(e, TagEvent)])
        cls.first_detection = cls.detections[0]
        # Bag mode's known-start series of the same bag.
        cls.tags = load_tags(rospy.get_param('~tags'))
        cls.known = run(events, cls.tags, load_params()).steps
        cls.nodes = {ns: Node(ns) for ns in NODES}
        cls._bag_mode()
        cls._live()

    @classmethod
    def _bag_mode(cls):
        """Requests to the bag-mode node while it reads the bag (paced at 10x, 9.4 s)."""
        node = cls.nodes['bag']
        deadline = rospy.get_time() + 30.0
        while len(node.estimates) < 150 and rospy.get_time() < deadline:
            rospy.sleep(0.02)
        cls.bag_reset = node.global_localization()
        deadline = rospy.get_time() + 30.0
        while len(node.estimates) < 400 and rospy.get_time() < deadline:
            rospy.sleep(0.02)
        # 4 m from where the robot is now, along x.
        x, y, theta = ts.pose_at(cls.truth, node.estimates[-1].header.stamp.to_sec())
        cls.far = (x + 4.0 if x < 5.0 else x - 4.0, y, theta)
        cls.bag_far = node.send_initialpose(cls.far, np.diag([0.01, 0.01, 0.01]))
        wait_until_quiet(lambda: len(node.estimates), quiet=2.0, limit=30.0)

    @classmethod
    def _live(cls):
        """Requests to the live nodes, then the bag played into all three."""
        cls.seeded = cls.nodes['seeded'].send_initialpose(
            TRUE_START, np.diag([0.05 ** 2, 0.05 ** 2, math.radians(5.0) ** 2]))
        cls.reset = cls.nodes['global'].global_localization()
        # -d 1: a second after advertising for every node to connect (wait-for-subscribers
        # waits for the first).
        player = subprocess.Popen(
            ['rosbag', 'play', '-q', '-d', '1', '--wait-for-subscribers', '-r', '10',
             rospy.get_param('~bag'), '--topics', '/odom', '/tag_detections'],
            stdout=subprocess.DEVNULL)
        try:
            wrong = cls.nodes['wrong']
            deadline = rospy.get_time() + 30.0
            while len(wrong.estimates) < 200 and rospy.get_time() < deadline:
                rospy.sleep(0.02)
            x, y, theta = ts.pose_at(cls.truth, wrong.estimates[-1].header.stamp.to_sec())
            cls.wrong_pose = (x + WRONG_BY[0], y + WRONG_BY[1], theta + WRONG_BY[2])
            cls.wrong = wrong.send_initialpose(cls.wrong_pose, RVIZ_COVARIANCE)
            player.wait(60.0)
        finally:
            if player.poll() is None:
                player.kill()
        for ns in ('seeded', 'wrong', 'global'):
            wait_until_quiet(lambda: len(cls.nodes[ns].estimates), quiet=2.0, limit=20.0)

    @classmethod
    def tearDownClass(cls):
        for ns in NODES:
            remove_run_files(rospy.get_param('/%s/grid_localization/output' % ns))

    def test_bag_mode_global_localization_then_initialpose_while_the_bag_is_read(self):
        self.assertIsNotNone(self.bag_reset, 'no amcl_pose with a uniform covariance after '
                             'global_localization')
        np.testing.assert_allclose(_planar(self.bag_reset), UNIFORM, rtol=1e-6)
        self.assertIsNotNone(self.bag_far, 'no amcl_pose at the initialpose sent')
        reset_at = self.bag_reset.header.stamp.to_sec()
        far_at = self.bag_far.header.stamp.to_sec()
        stamps, errors, _ = self.nodes['bag'].errors(self.truth, reset_at)
        before = stamps < far_at
        found = _within(stamps[before], errors[before], 0.25, reset_at)
        self.assertIsNotNone(found, 'not found again after global_localization')
        self.assertLess(found - reset_at, 10.0)
        x, y, _ = ts.pose_at(self.truth, far_at)
        # The belief went where it was sent, 4 m and more from the truth ...
        self.assertGreater(math.hypot(self.far[0] - x, self.far[1] - y), 3.0)
        stamps, errors, _ = self.nodes['bag'].errors(self.truth, far_at)
        # ... and detections brought it back before the end of the bag.
        back = _within(stamps, errors, 0.25, far_at)
        self.assertIsNotNone(back, 'never back within 0.25 m: last %.2f m' % errors[-1])
        print('bag mode: found again %.2f s after global_localization, back %.2f s after an '
              'initialpose 4 m off' % (found - reset_at, back - far_at))

    def test_initialpose_corrects_a_wrong_start(self):
        self.assertIsNotNone(self.seeded, 'no amcl_pose at the initialpose sent')
        np.testing.assert_allclose(np.sqrt(np.diag(_planar(self.seeded))),
                                   [0.05, 0.05, math.radians(5.0)], rtol=0.02)
        live = self.nodes['seeded'].estimates
        self.assertEqual(len(live), len(self.known))
        for m, s in zip(live, self.known):
            self.assertEqual((m.step, m.i, m.j, m.k), (s.kind,) + s.index, s.stamp)
            self.assertAlmostEqual(m.header.stamp.to_sec(), s.stamp, places=6)
            self.assertLess(math.hypot(m.x - s.pose[0], m.y - s.pose[1]), 0.01, s.stamp)
        _, errors, _ = self.nodes['seeded'].errors(self.truth)
        self.assertLessEqual(np.median(errors), 0.10)

    def test_a_wrong_initialpose_is_corrected_by_detections(self):
        self.assertIsNotNone(self.wrong, 'no amcl_pose at the initialpose sent')
        # The filter's grid ends 1 m below y = 0, 2.3 sd from the pose: y's variance is 6 %
        # smaller there.
        np.testing.assert_allclose(np.diag(_planar(self.wrong)), np.diag(RVIZ_COVARIANCE),
                                   rtol=0.1)
        # The rest is the re-seeded belief's own spread about its estimate, which depends on
        # where the pose falls on the grid (the states it is split into, the estimate's window:
        # a cross term up to 7e-3 m^2 at some poses of this run): the filter's own, re-seeded
        # there. The pose published can already hold the motion of one odometry message that
        # arrived with the request (a loaded machine), which adds a few 1e-4 m^2: 1e-3 is still
        # 0.4 % of the variances sent.
        seeded = build(load_params(), self.tags)
        seeded.reseed(self.wrong_pose, RVIZ_COVARIANCE)
        np.testing.assert_allclose(_planar(self.wrong), seeded.covariance(), rtol=0.01,
                                   atol=1e-3)
        sent_at = self.wrong.header.stamp.to_sec()
        x, y, _ = ts.pose_at(self.truth, sent_at)
        pose = _pose(self.wrong)
        self.assertGreater(math.hypot(pose[0] - x, pose[1] - y), 0.45)
        stamps, errors, _ = self.nodes['wrong'].errors(self.truth, sent_at)
        detection = self.detections[self.detections > sent_at][0]
        corrected = _within(stamps, errors, 0.3, detection)
        self.assertIsNotNone(corrected, 'never within 0.3 m for good')
        seconds = corrected - detection
        print('a wrong initialpose (0.5 m, 20 deg off; 0.5 m, 15 deg spread) at %.2f s of the '
              'bag: within 0.3 m %.2f s after the first detection after it (%.2f s after it), '
              'for good' % (sent_at - self.first_detection, seconds, detection - sent_at))
        self.assertLess(seconds, 5.0)

    def test_global_localization_discards_a_wrong_start(self):
        self.assertIsNotNone(self.reset, 'no amcl_pose with a uniform covariance')
        np.testing.assert_allclose(_planar(self.reset), UNIFORM, rtol=1e-6)
        stamps, errors, _ = self.nodes['global'].errors(self.truth)
        found = _within(stamps, errors, 0.25, self.first_detection)
        self.assertIsNotNone(found, 'never within 0.25 m for good')
        print('global_localization before the play: within 0.25 m %.2f s after the first '
              'detection, for good' % (found - self.first_detection))
        self.assertLess(found - self.first_detection, 10.0)


if __name__ == '__main__':
    rospy.init_node('check_localize_requests')
    rostest.rosrun('lab4', 'localize_requests', TestLocalizeRequests)
