"""lab4.nodes.live_source without a master: rospy's subscriptions and clock are stand-ins, the
messages are handed to the callbacks as rospy would (with their connection headers)."""
import types
from io import BytesIO

import genpy.dynamic
import pytest
import rospy
from nav_msgs.msg import Odometry

from lab4.localization.apriltag_msg import DEFINITION, MD5SUM
from lab4.localization.bag_reader import OdomEvent, TagEvent
from lab4.nodes import live_source
from lab4.nodes.bag_player import BagPlayer
from lab4.nodes.live_source import LiveSource

# The newer apriltag_ros package's name for the same definition.
NEWER = 'apriltag_ros/AprilTagDetectionArray'


@pytest.fixture
def ros(monkeypatch):
    """Subscriptions recorded ({topic: (class, callback, kind)}), a settable clock and
    shutdown."""
    state = dict(subscriptions={}, time=100.0, shutdown=False)

    def subscriber(topic, data_class, callback, kind, **kwargs):
        state['subscriptions'][topic] = (data_class, callback, kind)
    monkeypatch.setattr(rospy, 'Subscriber', subscriber)
    monkeypatch.setattr(rospy, 'get_time', lambda: state['time'])
    monkeypatch.setattr(rospy, 'is_shutdown', lambda: state['shutdown'])
    monkeypatch.setattr(live_source, 'IDLE', 0.0)
    monkeypatch.setattr(live_source, 'SETTLE', 0.0)
    monkeypatch.setattr(live_source, 'QUIET', 0.0)
    return state


def _odometry(seq, stamp, x):
    msg = Odometry()
    msg.header.seq = seq
    msg.header.stamp = rospy.Time.from_sec(stamp)
    msg.header.frame_id = 'odom'
    msg.child_frame_id = 'base_footprint'
    msg.pose.pose.position.x = x
    msg.pose.pose.orientation.w = 1.0
    msg._connection_header = {'callerid': '/robot', 'md5sum': Odometry._md5sum}
    return msg


def _tags(stamp, tag_id=50, type_name=NEWER, md5=None, buff=None):
    """A detection array as the AnyMsg subscription gets it, from a publisher of `type_name`
    (its class built from lab4.bag's definition under that package's name)."""
    package = type_name.split('/')[0]
    classes = genpy.dynamic.generate_dynamic(
        type_name, DEFINITION.replace('apriltags_ros/', package + '/'))
    array_class, detection_class = classes[type_name], classes[package + '/AprilTagDetection']
    detection = detection_class(id=tag_id, size=0.16)
    detection.pose.header.stamp = rospy.Time.from_sec(stamp)
    detection.pose.pose.position.z = 2.0
    data = BytesIO()
    array_class(detections=[detection]).serialize(data)
    msg = rospy.AnyMsg()
    msg._buff = data.getvalue() if buff is None else buff
    msg._connection_header = {'callerid': '/detector', 'type': type_name,
                              'md5sum': md5 or array_class._md5sum}
    return msg


def _deliver(ros, source, topic, msg):
    _, callback, kind = ros['subscriptions'][topic]
    callback(msg, kind)


def _events(source, ros):
    """Every event until the stream is quiet, then shutdown's drain."""
    out = []
    for event in source.events():
        if event is None:
            if ros['shutdown']:
                continue
            ros['shutdown'] = True
        else:
            out.append(event)
    return out


def test_the_same_definition_under_another_package_name_has_lab4_bags_md5():
    assert genpy.dynamic.generate_dynamic(
        NEWER, DEFINITION.replace('apriltags_ros/', 'apriltag_ros/'))[NEWER]._md5sum == MD5SUM


def test_events_come_in_stamp_order_in_robot_frame(ros):
    source = LiveSource('/odom', '/tag_detections', 0.5)
    assert ros['subscriptions']['/odom'][0] is Odometry
    assert ros['subscriptions']['/tag_detections'][0] is rospy.AnyMsg
    for n in range(8):
        _deliver(ros, source, '/odom', _odometry(n, 0.1 * n, 0.01 * n))
        if n == 4:   # stamped 0.15 s, arriving after the odometry of 0.4 s
            _deliver(ros, source, '/tag_detections', _tags(0.15))
    events = _events(source, ros)
    assert [round(e.stamp, 3) for e in events] == [0.0, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6,
                                                   0.7]
    tag = events[2]
    # camera2Robot: the camera's z ahead is the robot's x.
    assert isinstance(tag, TagEvent) and tag.tags == ((50, 2.0, -0.0, 0.0),)
    assert isinstance(events[1], OdomEvent) and events[1].x == pytest.approx(0.01)
    assert source.buffer.late == 0 and source.received() == 9
    assert source.frames() == ('odom', 'base_footprint')
    assert source.odometry().shape == (8, 4)
    assert '0 events late' in source.summary()


def test_a_publisher_of_another_definition_is_skipped_counted_and_named_once(ros):
    warnings = []
    source = LiveSource('/odom', '/tag_detections', 0.5, warn=warnings.append)
    for n in range(3):
        _deliver(ros, source, '/tag_detections',
                 _tags(0.1 * n, type_name='apriltag_ros/AprilTagDetectionArray',
                       md5='2b6c03434883a5c9897c13b5594dbd91'))
    _deliver(ros, source, '/tag_detections', _tags(0.5, buff=b'\x01\x00'))
    _deliver(ros, source, '/odom', _odometry(0, 0.0, 0.0))
    assert [type(e) for e in _events(source, ros)] == [OdomEvent]
    assert source.skipped == dict(foreign=3, malformed=1, overflow=0)
    assert len(warnings) == 2
    assert warnings[0].startswith('/tag_detections from /detector is apriltag_ros/'
                                  'AprilTagDetectionArray (md5 2b6c03434883a5c9897c13b5594dbd91),'
                                  ' not the AprilTag array of lab4.bag')
    assert 'does not decode' in warnings[1]


def test_odometry_sequence_gaps_are_counted(ros):
    source = LiveSource('/odom', '/tag_detections', 0.5)
    for seq in (10, 11, 14, 15):
        _deliver(ros, source, '/odom', _odometry(seq, 0.1 * seq, 0.0))
    _events(source, ros)
    assert source.seq_gaps == 2


def test_the_frames_parameters_win_over_the_messages(ros):
    warnings = []
    source = LiveSource('/odom', '/tag_detections', 0.5, 'robot/odom', 'robot/base_link',
                        warn=warnings.append)
    assert source.frames() == ('robot/odom', 'robot/base_link')
    _deliver(ros, source, '/odom', _odometry(0, 0.0, 0.0))
    _events(source, ros)
    assert len(warnings) == 1 and 'not of ~base_frame_id robot/base_link' in warnings[0]


def test_a_quiet_stream_releases_what_it_holds(ros, monkeypatch):
    # Without a newer message nothing would come out; once no message has arrived for the
    # reorder delay of ROS time and QUIET s of wall time, everything held does (a paused or
    # ended stream).
    monkeypatch.setattr(live_source, 'QUIET', 3600.0)
    source = LiveSource('/odom', '/tag_detections', 0.5)
    _deliver(ros, source, '/odom', _odometry(0, 0.0, 0.0))
    events = source.events()
    assert next(events) is None
    ros['time'] += 0.6
    assert next(events) is None      # 0.6 s of ROS time, but not of wall time
    monkeypatch.setattr(live_source, 'QUIET', 0.0)
    assert isinstance(next(events), OdomEvent)


def test_a_play_stopped_by_the_same_ctrl_c_is_cut_short(ros):
    # Ctrl-C in a terminal reaches rosbag play too: it may have exited before the node sees its
    # shutdown. A run that has not received what the player holds is cut short all the same.
    player = BagPlayer('lab4.bag', 1.0, ('/odom', '/tag_detections'), expected=10)
    player.process = types.SimpleNamespace(poll=lambda: -2)
    source = LiveSource('/odom', '/tag_detections', 0.5, player=player)
    _deliver(ros, source, '/odom', _odometry(0, 0.0, 0.0))
    ros['shutdown'] = True
    assert [type(e) for e in source.events()] == [OdomEvent]
    assert source.interrupted


def test_what_a_long_run_keeps_is_bounded(ros, monkeypatch):
    # An 8-hour run at 30 Hz kept every arrival, timing and odometry pose (about 200 MB): the
    # odometry is evenly thinned to ODOMETRY_KEPT poses, the first and the latest kept, and the
    # timings are kept as bucket counts, which do not grow with the messages.
    monkeypatch.setattr(live_source, 'ODOMETRY_KEPT', 16)
    source = LiveSource('/odom', '/tag_detections', 0.5)
    n = 300
    for seq in range(n):
        _deliver(ros, source, '/odom', _odometry(seq, 0.1 * seq, 0.01 * seq))
    events = _events(source, ros)
    assert source.counts['odom'] == n
    poses = source.odometry()
    assert 8 <= len(poses) <= 16
    assert poses[0, 0] == 0.0 and poses[-1, 0] == pytest.approx(0.1 * (n - 1))
    spacing = {round(v, 6) for v in poses[1:-1, 0] - poses[:-2, 0]}
    assert len(spacing) == 1        # evenly spaced in the run
    held = (len(source._seconds.counts), len(source._latency.counts),
            len(source._gaps.gaps.counts) + len(source._gaps._held))
    assert all(h < 200 for h in held), held
    assert len(source._seconds) == len(source._latency) == len(events) == n
    line = source.summary()
    assert 'processing median' in line and 'nan' not in line


def test_a_filter_that_falls_behind_drops_the_oldest_messages_counted_and_warned(ros,
                                                                                  monkeypatch):
    # The inbox holds at most MOST_WAITING messages: 25 arrive before the loop takes any (a
    # filter far behind), the 20 oldest are dropped, each counted (and still received, so a
    # player's end is seen); one warning for them (the 1st and 10th drop were passed), the next
    # at the 100th, not one per drop.
    monkeypatch.setattr(live_source, 'MOST_WAITING', 5)
    warnings = []
    source = LiveSource('/odom', '/tag_detections', 0.5, warn=warnings.append)
    for seq in range(25):
        _deliver(ros, source, '/odom', _odometry(seq, 0.1 * seq, 0.01 * seq))
    assert len(source._inbox) == 5
    events = _events(source, ros)
    assert [round(e.stamp, 3) for e in events] == [2.0, 2.1, 2.2, 2.3, 2.4]
    assert source.skipped['overflow'] == 20 and source.received() == 25
    assert len(warnings) == 1 and '20 dropped so far' in warnings[0]
    for seq in range(25, 30):
        _deliver(ros, source, '/odom', _odometry(seq, 0.1 * seq, 0.01 * seq))
    assert len(_events(source, ros)) == 5 and len(warnings) == 1   # nothing more dropped
    assert '(20 dropped)' in source.summary()
    for seq in range(30, 120):
        _deliver(ros, source, '/odom', _odometry(seq, 0.1 * seq, 0.01 * seq))
    assert len(_events(source, ros)) == 5 and source.skipped['overflow'] == 105
    assert len(warnings) == 2 and '105 dropped so far' in warnings[1]
    # Keeping up again: the messages come one by one and none is dropped.
    source = LiveSource('/odom', '/tag_detections', 0.5, warn=warnings.append)
    for seq in range(12):
        _deliver(ros, source, '/odom', _odometry(seq, 0.1 * seq, 0.0))
        source._take()
    assert source.skipped['overflow'] == 0 and len(warnings) == 2
