"""ROS node: publish the AprilTag detections of a bag in the robot frame as lab4/TagObservation."""
import sys

import rospy
from geometry_msgs.msg import Point

from lab4.localization.bag_reader import DEFAULT_TOPICS, BagError, TagEvent, read_bag
from lab4.msg import TagObservation
from lab4.nodes.params import user_path


class TagFramesNode(object):
    """Reads ~bag and publishes every non-empty detection array on `tags_robot`, in stamp order."""

    def __init__(self):
        self.bag = rospy.get_param('~bag', None)
        self.odom_topic = rospy.get_param('~odom_topic', DEFAULT_TOPICS['odom_topic'])
        self.tag_topic = rospy.get_param('~tag_topic', DEFAULT_TOPICS['tag_topic'])
        self.frame_id = rospy.get_param('~frame_id', 'base_footprint')
        self.pub = rospy.Publisher('tags_robot', TagObservation, queue_size=1000)

    def run(self):
        if self.bag is None:
            rospy.logfatal('error: parameter ~bag not set (roslaunch lab4 tag_frames.launch bag:=BAG, '
                           'or rosrun lab4 tag_frames _bag:=BAG)')
            return 2
        try:
            stream = read_bag(user_path(self.bag), self.odom_topic, self.tag_topic)
        except BagError as err:
            rospy.logfatal('error: %s', err)
            return 2
        rospy.loginfo(stream.summary())
        # Give late subscribers (rostest, rostopic echo) a moment to connect before streaming.
        rospy.sleep(rospy.get_param('~start_delay', 1.0))
        for event in stream.events:
            if rospy.is_shutdown():
                break
            if isinstance(event, TagEvent):
                msg = TagObservation(ids=[t[0] for t in event.tags],
                                     positions=[Point(*t[1:]) for t in event.tags])
                msg.header.stamp = rospy.Time.from_sec(event.stamp)
                msg.header.frame_id = self.frame_id
                self.pub.publish(msg)
        rospy.loginfo('published %d tag observations', stream.counts['tag_events'])
        rospy.spin()
        return 0


def main():
    rospy.init_node('tag_frames')
    sys.exit(TagFramesNode().run())
