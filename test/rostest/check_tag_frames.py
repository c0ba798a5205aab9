#!/usr/bin/env python3
"""rostest: /tags_robot carries lab4.bag's 610 detection arrays, in the robot frame and in order,
and the node ends once they are out."""
import unittest

import rospy
import rostest

from lab4.msg import TagObservation
from lab4.nodes.watch import node_answers


class TestTagFrames(unittest.TestCase):

    def test_published_observations(self):
        received = []
        rospy.Subscriber('tags_robot', TagObservation, received.append, queue_size=1000)
        deadline = rospy.Time.now() + rospy.Duration(40)
        while len(received) < 610 and rospy.Time.now() < deadline and not rospy.is_shutdown():
            rospy.sleep(0.1)
        self.assertEqual(len(received), 610)
        first = received[0]
        self.assertEqual(first.header.frame_id, 'base_footprint')
        self.assertEqual(first.ids[0], 30)
        # camera (0.725, 0.049, 2.607) in the optical frame is 2.6 m ahead, 0.73 m right
        self.assertAlmostEqual(first.positions[0].x, 2.60727, places=4)
        self.assertAlmostEqual(first.positions[0].y, -0.72507, places=4)
        stamps = [m.header.stamp.to_sec() for m in received]
        self.assertEqual(stamps, sorted(stamps))
        while node_answers('/tag_frames') and rospy.Time.now() < deadline:
            rospy.sleep(0.1)
        self.assertFalse(node_answers('/tag_frames'), 'tag_frames still runs after its bag')


if __name__ == '__main__':
    rospy.init_node('check_tag_frames')
    rostest.rosrun('lab4', 'tag_frames_stream', TestTagFrames)
