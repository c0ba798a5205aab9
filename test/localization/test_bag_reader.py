import math
import os

import pytest

from lab4.common.paths import PKG_DIR
from lab4.localization import bag_reader
from lab4.localization.bag_reader import (BagError, OdomEvent, TagEvent, read_bag,
                                          yaw_from_quaternion)

SYNTHETIC_BAG = os.path.join(PKG_DIR, 'data', 'synthetic.bag')


@pytest.fixture(scope='module')
def stream(lab4_bag):
    return read_bag(lab4_bag)


def test_counts_on_lab4_bag(stream):
    odom = [e for e in stream.events if isinstance(e, OdomEvent)]
    tags = [e for e in stream.events if isinstance(e, TagEvent)]
    assert len(odom) == 3384
    assert len(tags) == 610
    assert stream.counts['empty_tag_arrays'] == 149
    assert stream.counts['tag_arrays'] == 759
    sizes = [len(e.tags) for e in tags]
    assert [sizes.count(n) for n in (1, 2, 3, 4)] == [420, 93, 81, 16]


def test_events_are_time_ordered_by_header_stamp(stream):
    stamps = [e.stamp for e in stream.events]
    assert all(a <= b for a, b in zip(stamps, stamps[1:]))
    # Header stamps, not bag time: the first detection array is older than the first odometry.
    assert isinstance(stream.events[0], TagEvent)


def test_first_odometry_pose_is_origin(stream):
    first = next(e for e in stream.events if isinstance(e, OdomEvent))
    assert (first.x, first.y, first.yaw) == (0.0, 0.0, 0.0)


def test_tags_are_in_robot_frame(stream):
    first = stream.events[0]
    tag_id, x, y, z = first.tags[0]
    assert tag_id == 30
    # camera (0.725, 0.049, 2.607) -> robot (2.607, -0.725, 0.049)
    assert (x, y, z) == pytest.approx((2.60727, -0.72507, 0.04899), abs=1e-5)
    ids = {t[0] for e in stream.events if isinstance(e, TagEvent) for t in e.tags}
    assert ids == {0, 4, 8, 9, 10, 11, 12, 13, 30, 33, 37, 39}


def test_yaw_from_quaternion():
    assert yaw_from_quaternion(0, 0, 0, 1) == pytest.approx(0.0)
    assert yaw_from_quaternion(0, 0, math.sin(0.4), math.cos(0.4)) == pytest.approx(0.8)
    assert yaw_from_quaternion(0, 0, 1, 0) == pytest.approx(math.pi)


def test_truncated_bag(lab4_bag, tmp_path):
    truncated = tmp_path / 'truncated.bag'
    with open(lab4_bag, 'rb') as src:
        truncated.write_bytes(src.read(300000))
    with pytest.raises(BagError, match='truncated'):
        read_bag(str(truncated))


def test_missing_bag(tmp_path):
    with pytest.raises(BagError, match='not found'):
        read_bag(str(tmp_path / 'nope.bag'))


def test_not_a_bag(tmp_path):
    junk = tmp_path / 'junk.bag'
    junk.write_text('this is not a bag\n')
    with pytest.raises(BagError, match='cannot read'):
        read_bag(str(junk))


def test_wrong_topic(lab4_bag):
    with pytest.raises(BagError, match='no topic /odometry'):
        read_bag(lab4_bag, odom_topic='/odometry')


def _corrupt(src, dst):
    """Copy the bag at `src` to `dst` with NaN in the 3rd odometry message's x and inf in the
    first detection of the first array that holds two or more."""
    import rosbag
    odom_seen, tag_done = 0, False
    with rosbag.Bag(src) as bag_in, rosbag.Bag(dst, 'w') as bag_out:
        for topic, msg, t, header in bag_in.read_messages(return_connection_header=True):
            if topic == '/odom':
                odom_seen += 1
                if odom_seen == 3:
                    msg.pose.pose.position.x = float('nan')
            elif len(msg.detections) >= 2 and not tag_done:
                msg.detections[0].pose.pose.position.z = float('inf')
                tag_done = True
            bag_out.write(topic, msg, t, connection_header=header)


def test_non_finite_values_are_skipped_and_counted(tmp_path):
    clean = read_bag(SYNTHETIC_BAG)
    bad = str(tmp_path / 'nonfinite.bag')
    _corrupt(SYNTHETIC_BAG, bad)
    stream = read_bag(bad)
    assert clean.counts['nonfinite'] == 0
    assert stream.counts['nonfinite'] == 2
    assert stream.counts['odom'] == clean.counts['odom']          # read, then skipped
    odom = lambda s: [e for e in s.events if isinstance(e, OdomEvent)]
    assert len(odom(stream)) == len(odom(clean)) - 1
    assert stream.counts['detections'] == clean.counts['detections'] - 1
    assert stream.counts['tag_events'] == clean.counts['tag_events']
    assert all(math.isfinite(v) for e in stream.events
               for v in ((e.stamp, e.x, e.y, e.yaw) if isinstance(e, OdomEvent)
                         else [e.stamp] + [c for tag in e.tags for c in tag]))
    assert '2 non-finite values skipped' in stream.summary()


def _tags_only(src, dst):
    """Copy the bag at `src` to `dst` without its /odom messages."""
    import rosbag
    with rosbag.Bag(src) as bag_in, rosbag.Bag(dst, 'w') as bag_out:
        for topic, msg, t, header in bag_in.read_messages(topics=['/tag_detections'],
                                                          return_connection_header=True):
            bag_out.write(topic, msg, t, connection_header=header)


def test_a_topic_of_none_is_neither_required_nor_read(tmp_path):
    tags_only = str(tmp_path / 'tags_only.bag')
    _tags_only(SYNTHETIC_BAG, tags_only)
    with pytest.raises(BagError, match='has no topic /odom'):
        read_bag(tags_only)
    stream = read_bag(tags_only, odom_topic=None)
    clean = read_bag(SYNTHETIC_BAG)
    assert all(isinstance(e, TagEvent) for e in stream.events)
    assert stream.counts['tag_events'] == clean.counts['tag_events'] > 0
    assert stream.summary().startswith('read tags_only.bag: %d /tag_detections messages'
                                       % clean.counts['tag_arrays'])
    odometry = read_bag(SYNTHETIC_BAG, tag_topic=None)
    assert all(isinstance(e, OdomEvent) for e in odometry.events)
    assert len(odometry.events) == clean.counts['odom']
    assert '/tag_detections' not in odometry.summary()


@pytest.mark.parametrize('topics, message', [
    (dict(odom_topic=5), 'the odometry topic (odom_topic) must be a topic name such as /odom, '
                         'got 5'),
    (dict(tag_topic=True), 'the detection topic (tag_topic) must be a topic name such as '
                           '/tag_detections, got True'),
    (dict(odom_topic=''), "the odometry topic (odom_topic) must be a topic name such as /odom, "
                          "got ''"),
])
def test_a_topic_that_is_not_a_name_is_a_bag_error(topics, message):
    # rosrun lab4 grid_localization _odom_topic:=5 hands over an int.
    with pytest.raises(BagError) as err:
        read_bag(SYNTHETIC_BAG, **topics)
    assert str(err.value) == message


def _copy(src, dst, compression):
    """Copy the bag at `src` to `dst`, its chunks compressed with `compression`."""
    import rosbag
    with rosbag.Bag(src) as bag_in, rosbag.Bag(dst, 'w', compression=compression) as bag_out:
        for topic, msg, t, header in bag_in.read_messages(return_connection_header=True):
            bag_out.write(topic, msg, t, connection_header=header)


def test_the_direct_parse_reads_what_rosbag_reads(tmp_path, monkeypatch):
    # bag_reader parses lab4-style bags itself; rosbag reads anything else. Both give the same
    # events and counts, compressed chunks included.
    bags = [SYNTHETIC_BAG]
    for compression in ('bz2', 'lz4'):
        bags.append(str(tmp_path / ('%s.bag' % compression)))
        _copy(SYNTHETIC_BAG, bags[-1], compression)
    direct = [read_bag(bag) for bag in bags]
    calls = []

    def unusual(*args):
        calls.append(args)
        raise bag_reader._Unusual('test')
    monkeypatch.setattr(bag_reader, '_direct', unusual)
    via_rosbag = [read_bag(bag) for bag in bags]
    assert len(calls) == len(bags)
    for a, b in zip(direct, via_rosbag):
        assert a.events == b.events and a.counts == b.counts and a.events


def test_a_bag_of_other_message_types_is_left_to_rosbag(tmp_path):
    # /odom carrying another type: the direct parser declines, rosbag's reading says why.
    import rosbag
    from std_msgs.msg import String
    odd = str(tmp_path / 'odd.bag')
    with rosbag.Bag(odd, 'w') as bag:
        bag.write('/odom', String('x'))
        bag.write('/tag_detections', String('y'))
    with pytest.raises(BagError, match='damaged or not a lab4 bag'):
        read_bag(odd)
