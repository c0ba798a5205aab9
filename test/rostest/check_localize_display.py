#!/usr/bin/env python3
"""rostest: what grid_localization shows in rviz - tag markers, belief grid, paths, pose, rays, tf.

Listens to the whole run, then checks the content of every display topic against the tag map and
the grid, and that tf map -> base_footprint is the estimate the node printed.
"""
import math
import os
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid, Path
from visualization_msgs.msg import Marker, MarkerArray

from lab4.localization.tag_map import load_tags
from lab4.localization.trajectory_log import read_trajectory
from lab4.msg import PoseEstimate
from localize_run import remove_run_files, wait_until_quiet

# The filter node publishes its printed estimate here; its parameters hold the grid.
ESTIMATE_TOPIC = '/estimate'
FILTER_NODE = '/grid_localization'


def _yaw(q):
    return 2.0 * math.atan2(q.z, q.w)


def _angle_diff(a, b):
    return abs((a - b + math.pi) % (2.0 * math.pi) - math.pi)


class Recorder(object):
    """Every message of the display topics, kept in arrival order."""

    def __init__(self):
        self.msgs = {name: [] for name in ('tags', 'belief', 'estimate_path', 'odometry_path',
                                           'pose', 'rays', 'printed')}
        self.tf_buffer = tf2_ros.Buffer(rospy.Duration(600.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        display = [rospy.Subscriber(topic, kind, self.msgs[name].append, queue_size=None)
                   for name, topic, kind in (('tags', 'tag_markers', MarkerArray),
                                             ('belief', 'belief', OccupancyGrid),
                                             ('estimate_path', 'estimate_path', Path),
                                             ('odometry_path', 'odometry_path', Path),
                                             ('pose', 'estimate_pose', PoseStamped),
                                             ('rays', 'detection_rays', Marker))]
        # The node starts its run when `estimate` has a subscriber (wait_for_subscribers): take
        # that one last, once every display topic is connected, so no topic misses the start.
        deadline = rospy.get_time() + 30.0
        while (any(s.get_num_connections() == 0 for s in display)
               and rospy.get_time() < deadline and not rospy.is_shutdown()):
            rospy.sleep(0.05)
        rospy.Subscriber(ESTIMATE_TOPIC, PoseEstimate, self.msgs['printed'].append,
                         queue_size=None)

    def wait_for_end(self):
        """Until the estimate pose stops changing (the bag is done)."""
        wait_until_quiet(lambda: len(self.msgs['pose']))


class TestLocalizeDisplay(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.rec = Recorder()
        cls.rec.wait_for_end()
        cls.tags = load_tags(rospy.get_param('~tags'))
        cls.msgs = cls.rec.msgs
        cls.csv_path = rospy.get_param(FILTER_NODE + '/output')

    @classmethod
    def tearDownClass(cls):
        remove_run_files(cls.csv_path)

    def test_tag_markers(self):
        self.assertTrue(self.msgs['tags'], 'no MarkerArray on tag_markers')
        markers = self.msgs['tags'][-1].markers
        cubes = [m for m in markers if m.type == Marker.CUBE]
        labels = [m for m in markers if m.type == Marker.TEXT_VIEW_FACING]
        self.assertEqual(len(cubes), len(self.tags))
        self.assertEqual(sorted(int(m.text) for m in labels), sorted(self.tags))
        for m in markers:
            self.assertEqual(m.header.frame_id, 'map')
        positions = sorted((m.pose.position.x, m.pose.position.y, m.pose.position.z) for m in cubes)
        for got, want in zip(positions, sorted(self.tags.values())):
            for a, b in zip(got, want):
                self.assertAlmostEqual(a, b, places=6)

    def test_belief_grid(self):
        self.assertTrue(self.msgs['belief'], 'no OccupancyGrid on belief')
        grid = self.msgs['belief'][-1]
        p = rospy.get_param(FILTER_NODE)
        cell = p['cell']
        self.assertAlmostEqual(grid.info.resolution, cell, places=6)
        self.assertEqual(grid.info.width, int(round((p['x_max'] - p['x_min']) / cell)))
        self.assertEqual(grid.info.height, int(round((p['y_max'] - p['y_min']) / cell)))
        self.assertAlmostEqual(grid.info.origin.position.x, p['x_min'], places=6)
        self.assertAlmostEqual(grid.info.origin.position.y, p['y_min'], places=6)
        self.assertEqual(grid.header.frame_id, 'map')
        self.assertEqual(len(grid.data), grid.info.width * grid.info.height)
        self.assertTrue(all(0 <= v <= 100 for v in grid.data))
        self.assertEqual(max(grid.data), 98, 'the most likely cell is the top of the scale')
        # The last grid is the last step's belief, and the printed estimate's cell is lit in it.
        last = self.msgs['printed'][-1]
        self.assertEqual(grid.header.stamp, last.header.stamp)
        self.assertGreater(grid.data[(last.j - 1) * grid.info.width + last.i - 1], 0)

    def test_paths_grow(self):
        for name in ('estimate_path', 'odometry_path'):
            paths = self.msgs[name]
            self.assertGreaterEqual(len(paths), 2, '%s was published %d times' % (name, len(paths)))
            lengths = [len(m.poses) for m in paths]
            self.assertEqual(lengths, sorted(lengths), name)
            self.assertGreater(lengths[-1], lengths[0], name)
            self.assertEqual(paths[-1].header.frame_id, 'map')
        # The estimated path ends where the estimate ended.
        end = self.msgs['estimate_path'][-1].poses[-1].pose.position
        last = self.msgs['printed'][-1]
        self.assertLess(math.hypot(end.x - last.x, end.y - last.y), 0.2)

    def test_pose_matches_printed_estimate(self):
        self.assertTrue(self.msgs['printed'], 'no estimate on %s' % ESTIMATE_TOPIC)
        pose = self.msgs['pose'][-1]
        last = self.msgs['printed'][-1]
        self.assertEqual(pose.header.stamp, last.header.stamp)
        self.assertAlmostEqual(pose.pose.position.x, last.x, places=6)
        self.assertAlmostEqual(pose.pose.position.y, last.y, places=6)
        self.assertLess(_angle_diff(_yaw(pose.pose.orientation), last.theta), 1e-6)

    def test_tf_map_to_base_is_estimate(self):
        last = self.msgs['printed'][-1]
        t = self.rec.tf_buffer.lookup_transform('map', 'base_footprint', last.header.stamp,
                                                rospy.Duration(5.0)).transform
        self.assertAlmostEqual(t.translation.x, last.x, places=6)
        self.assertAlmostEqual(t.translation.y, last.y, places=6)
        self.assertLess(_angle_diff(_yaw(t.rotation), last.theta), 1e-6)
        # ... and the last row of the trajectory CSV (the printed series, rounded).
        row = read_trajectory(self.csv_path)[-1]
        self.assertAlmostEqual(row['stamp'], last.header.stamp.to_sec(), places=5)
        self.assertAlmostEqual(t.translation.x, row['x'], delta=1e-4)
        self.assertAlmostEqual(t.translation.y, row['y'], delta=1e-4)
        self.assertLess(_angle_diff(_yaw(t.rotation), row['theta']), 1e-4)
        # REP 105: map -> odom carries the correction, odom -> base_footprint is odometry.
        self.assertTrue(self.rec.tf_buffer.can_transform('map', 'odom', last.header.stamp))
        self.assertTrue(self.rec.tf_buffer.can_transform('odom', 'base_footprint',
                                                         last.header.stamp))

    def test_png_beside_the_trajectory_csv(self):
        png = os.path.splitext(self.csv_path)[0] + '.png'
        deadline = rospy.get_time() + 20.0
        while not os.path.exists(png) and rospy.get_time() < deadline:
            rospy.sleep(0.2)
        with open(png, 'rb') as f:
            self.assertEqual(f.read(8), b'\x89PNG\r\n\x1a\n')

    def test_detection_rays(self):
        rays = [m for m in self.msgs['rays'] if m.action == Marker.ADD]
        self.assertTrue(rays, 'no detection rays')
        poses = {m.header.stamp: m.pose.position for m in self.msgs['pose']}
        checked = 0
        for m in rays:
            self.assertEqual(m.type, Marker.LINE_LIST)
            self.assertEqual(m.header.frame_id, 'map')
            self.assertTrue(m.points and len(m.points) % 2 == 0)
            robot = poses.get(m.header.stamp)
            if robot is None:
                continue
            checked += 1
            for start in m.points[::2]:
                self.assertAlmostEqual(start.x, robot.x, places=6)
                self.assertAlmostEqual(start.y, robot.y, places=6)
        self.assertGreater(checked, 0, 'no ray shares a stamp with an estimate pose')


if __name__ == '__main__':
    rospy.init_node('check_localize_display')
    rostest.rosrun('lab4', 'localize_display_content', TestLocalizeDisplay)
