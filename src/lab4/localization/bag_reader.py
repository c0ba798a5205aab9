"""Read a lab4-style bag into one stream of odometry and tag events ordered by header stamp.

AprilTag arrays are recorded 0.16-0.34 s (median 0.23 s) after the image they come from, so bag
receive time would put detections after odometry that is newer than them; the header stamps are
the truth.

Two ways to read, the same events: a bag in the format rosbag writes (version 2.0, indexed,
chunks uncompressed, bz2 or lz4) whose topics carry the two message types of lab4.bag
(nav_msgs/Odometry and apriltags_ros/AprilTagDetectionArray, known by their md5 sums) is parsed
here, record by record, reading only the fields the filter uses (header stamp, position,
orientation; tag id and position): importing rosbag and building a Python message object per
message cost four times the rest of the read (lab4.bag: docs/localization.md "Speed"). Anything
else (another version or message type, a truncated or unindexed bag, a file that is no bag) is
read through rosbag, which also gives the one-line reasons of what it cannot read.
"""
import math
import os
import struct
from collections import namedtuple

from lab4.common.command_files import file_problem
from lab4.localization.apriltag_msg import MD5SUM as APRILTAG_MD5
from lab4.localization.transformation import robot_frame_tag

DEFAULT_TOPICS = dict(odom_topic='/odom', tag_topic='/tag_detections')
# One odometry pose in the odom frame: stamp in seconds, yaw in radians.
OdomEvent = namedtuple('OdomEvent', 'stamp x y yaw')
# One non-empty detection array: tags is a tuple of (id, x, y, z) in the robot frame.
TagEvent = namedtuple('TagEvent', 'stamp tags')


class BagError(Exception):
    """A bag that cannot be used; the message is one line meant for the user."""


def yaw_from_quaternion(x, y, z, w):
    """Heading about +z of a quaternion (radians, -pi..pi)."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def _finite(*values):
    return all(map(math.isfinite, values))


class BagStream(object):
    """The time-ordered events of a bag and what was counted on the way."""

    def __init__(self, path, odom_topic, tag_topic, events, counts):
        self.path = path
        self.odom_topic = odom_topic
        self.tag_topic = tag_topic
        self.events = events
        self.counts = counts

    def tag_ids(self):
        """The set of tag ids detected in the bag."""
        return {tag[0] for e in self.events if isinstance(e, TagEvent) for tag in e.tags}

    def summary(self):
        c = self.counts
        parts = []
        if self.odom_topic:
            parts.append('%d %s messages' % (c['odom'], self.odom_topic))
        if self.tag_topic:
            parts.append('%d %s messages (%d empty skipped, %d non-empty), %d detections'
                         % (c['tag_arrays'], self.tag_topic, c['empty_tag_arrays'],
                            c['tag_events'], c['detections']))
        return 'read %s: %s, %d non-finite values skipped' % (
            os.path.basename(self.path), ', '.join(parts), c['nonfinite'])


def open_bag(path):
    """The rosbag.Bag at `path`, open for reading; BagError with a one-line reason."""
    import rosbag
    problem = file_problem(path)
    if problem:
        raise BagError('bag not found: %s' % path if not os.path.exists(path) else 'bag %s %s' % (path, problem))
    try:
        return rosbag.Bag(path)
    except rosbag.ROSBagUnindexedException:
        raise BagError('bag is truncated or unindexed: %s (try `rosbag reindex`)' % path)
    except (rosbag.ROSBagException, OSError, ValueError) as err:
        raise BagError('cannot read %s as a bag: %s' % (path, str(err).strip() or type(err).__name__))


ODOMETRY_MD5 = 'cd5e73d190d741a2f92e81eda573aca7'
MAGIC = b'#ROSBAG V2.0\n'
# Record op codes of the bag format 2.0.
MESSAGE, BAG_HEADER, CHUNK, CONNECTION = 0x02, 0x03, 0x05, 0x07
U32 = struct.Struct('<I').unpack_from
# Header seq, stamp (secs, nsecs) and the frame_id's length; seven float64 (position x, y, z,
# orientation x, y, z, w); an AprilTagDetection's id and size.
STAMPED = struct.Struct('<IIII').unpack_from
POSE = struct.Struct('<7d').unpack_from
DETECTION = struct.Struct('<id').unpack_from


class _Unusual(Exception):
    """A bag the direct parser leaves to rosbag."""


def _fields(data, pos, end):
    """{name: value bytes} of the record header data[pos:end]."""
    fields = {}
    while pos < end:
        n, = U32(data, pos)
        name, _, value = bytes(data[pos + 4:pos + 4 + n]).partition(b'=')
        fields[name] = value
        pos += 4 + n
    return fields


def _scan(data, pos, end, connections, messages):
    """Walk the records of data[pos:end]: connections into `connections` {id: (topic, md5)},
    messages into `messages` as (bag time, connection id, data) in file order, chunks
    decompressed and walked in turn."""
    while pos < end:
        size, = U32(data, pos)
        fields = _fields(data, pos + 4, pos + 4 + size)
        pos += 4 + size
        length, = U32(data, pos)
        pos += 4
        if pos + length > end:
            raise _Unusual('truncated')
        op = fields[b'op'][0]
        if op == MESSAGE:
            secs, nsecs = struct.unpack('<II', fields[b'time'])
            messages.append((secs + nsecs * 1e-9, U32(fields[b'conn'])[0],
                             data[pos:pos + length]))
        elif op == CHUNK:
            chunk = data[pos:pos + length]
            compression = fields[b'compression']
            if compression == b'bz2':
                import bz2
                chunk = memoryview(bz2.decompress(chunk))
            elif compression == b'lz4':
                import roslz4
                chunk = memoryview(roslz4.decompress(bytes(chunk)))
            elif compression != b'none':
                raise _Unusual('compression')
            _scan(chunk, 0, len(chunk), connections, messages)
        elif op == CONNECTION:
            header = _fields(data, pos, pos + length)
            connections[U32(fields[b'conn'])[0]] = (fields[b'topic'].decode(),
                                                    header[b'md5sum'].decode())
        elif op == BAG_HEADER and not U32(fields[b'index_pos'])[0]:
            raise _Unusual('unindexed')
        pos += length


def _string_end(data, pos):
    """The position after the length-prefixed string at `pos`."""
    n, = U32(data, pos)
    return pos + 4 + n


def _odometry(data):
    """(stamp, x, y, z, qx, qy, qz, qw) of a serialised nav_msgs/Odometry."""
    _, secs, nsecs, n = STAMPED(data, 0)
    pos = _string_end(data, 16 + n)
    return (float(secs) + float(nsecs) / 1e9,) + POSE(data, pos)


def _detections(data):
    """(stamp of the first detection or None, [(id, camera x, y, z)]) of a serialised
    apriltags_ros/AprilTagDetectionArray."""
    count, = U32(data, 0)
    pos, stamp, tags = 4, None, []
    for _ in range(count):
        tag_id, _ = DETECTION(data, pos)
        _, secs, nsecs, n = STAMPED(data, pos + 12)
        if stamp is None:
            stamp = float(secs) + float(nsecs) / 1e9
        pos += 28 + n
        tags.append((tag_id,) + POSE(data, pos)[:3])
        pos += 56
    return stamp, tags


def _direct(path, odom_topic, tag_topic):
    """(the bag's topics, [(topic, bag time, data)] of the wanted ones in bag time order), parsed
    directly; _Unusual where rosbag should read it."""
    try:
        with open(path, 'rb') as f:
            data = f.read()
    except OSError:
        raise _Unusual('unreadable')
    if not data.startswith(MAGIC):
        raise _Unusual('version')
    connections, messages = {}, []
    try:
        _scan(memoryview(data), len(MAGIC), len(data), connections, messages)
    except (struct.error, KeyError, IndexError, ValueError, UnicodeDecodeError, OSError):
        raise _Unusual('damaged')
    if not messages:
        raise _Unusual('empty')
    known = {odom_topic: ODOMETRY_MD5, tag_topic: APRILTAG_MD5}
    wanted = {}
    for conn, (topic, md5) in connections.items():
        if topic in known:
            if md5 != known[topic]:
                raise _Unusual('type')
            wanted[conn] = topic
    # rosbag yields messages in bag time order; a stable sort keeps the file's order of ties.
    picked = sorted((m for m in messages if m[1] in wanted), key=lambda m: m[0])
    return ({topic for topic, _ in connections.values()},
            [(wanted[conn], t, data) for t, conn, data in picked])


def read_bag(path, odom_topic=DEFAULT_TOPICS['odom_topic'],
             tag_topic=DEFAULT_TOPICS['tag_topic']):
    """Read `path` and return a BagStream; raise BagError with a one-line reason on bad input.

    A topic given as None is neither required nor read (a caller that needs only detections).
    """
    for what, name, topic in (('odometry', 'odom_topic', odom_topic),
                              ('detection', 'tag_topic', tag_topic)):
        # A parameter typed as a number (`_odom_topic:=5`) arrives as one.
        if topic is not None and not (isinstance(topic, str) and topic):
            raise BagError('the %s topic (%s) must be a topic name such as %s, got %r'
                           % (what, name, DEFAULT_TOPICS[name], topic))
    wanted = [t for t in (odom_topic, tag_topic) if t is not None]
    counts = new_counts()
    events = []
    if file_problem(path) is None:
        try:
            topics, messages = _direct(path, odom_topic, tag_topic)
        except _Unusual:
            pass
        else:
            _check_topics(path, wanted, topics)
            _events(messages, odom_topic, counts, events)
            return _stream(path, odom_topic, tag_topic, events, counts)
    import rosbag
    bag = open_bag(path)
    try:
        _check_topics(path, wanted, bag.get_type_and_topic_info().topics)
        for topic, msg, _ in bag.read_messages(topics=wanted):
            event = (odom_event if topic == odom_topic else tag_event)(msg, counts)
            if event is not None:
                events.append(event)
    except (rosbag.ROSBagException, OSError, ValueError, AttributeError) as err:
        raise BagError('%s is damaged or not a lab4 bag: %s' % (path, str(err).strip() or type(err).__name__))
    finally:
        bag.close()
    return _stream(path, odom_topic, tag_topic, events, counts)


def _check_topics(path, wanted, topics):
    """BagError when a wanted topic is not among the bag's `topics`."""
    missing = [t for t in wanted if t not in topics]
    if missing:
        raise BagError('%s has no topic %s (it has: %s)' % (
            path, ' or '.join(missing), ', '.join(sorted(topics)) or 'none'))


def new_counts():
    """What odom_event and tag_event count, all zero."""
    return dict(odom=0, tag_arrays=0, empty_tag_arrays=0, tag_events=0, detections=0, nonfinite=0)


def odom_event(msg, counts):
    """The OdomEvent of a nav_msgs/Odometry message, counted in `counts` (new_counts()); None
    (counted) when a value is not finite."""
    p = msg.pose.pose.position
    q = msg.pose.pose.orientation
    return _odom_event(counts, msg.header.stamp.to_sec(), p.x, p.y, q.x, q.y, q.z, q.w)


def tag_event(msg, counts):
    """The TagEvent (robot frame, camera2Robot) of an AprilTag detection array, counted in
    `counts`; None (counted) for an empty array or one with no finite detection."""
    detections = msg.detections
    stamp = detections[0].pose.header.stamp.to_sec() if detections else None
    return _tag_event(counts, stamp, [(d.id, d.pose.pose.position.x, d.pose.pose.position.y,
                                       d.pose.pose.position.z) for d in detections])


def _odom_event(counts, stamp, x, y, qx, qy, qz, qw):
    """odom_event of the values (stamp, position x, y, orientation quaternion)."""
    counts['odom'] += 1
    if not _finite(stamp, x, y, qx, qy, qz, qw):
        counts['nonfinite'] += 1
        return None
    return OdomEvent(stamp, x, y, yaw_from_quaternion(qx, qy, qz, qw))


def _tag_event(counts, stamp, detections):
    """tag_event of the array's first header stamp and its (id, camera x, y, z) detections."""
    counts['tag_arrays'] += 1
    if not detections:
        counts['empty_tag_arrays'] += 1
        return None
    tags = []
    for detection in detections:
        tag = robot_frame_tag(*detection)
        if _finite(*tag[1:]):
            tags.append(tag)
        else:
            counts['nonfinite'] += 1
    counts['detections'] += len(tags)
    if tags and math.isfinite(stamp):
        counts['tag_events'] += 1
        return TagEvent(stamp, tuple(tags))
    return None


def _events(messages, odom_topic, counts, events):
    """The events of the directly parsed `messages` (_direct), counted as rosbag's are."""
    for topic, _, data in messages:
        if topic == odom_topic:
            stamp, x, y, _, qx, qy, qz, qw = _odometry(data)
            event = _odom_event(counts, stamp, x, y, qx, qy, qz, qw)
        else:
            event = _tag_event(counts, *_detections(data))
        if event is not None:
            events.append(event)


def _stream(path, odom_topic, tag_topic, events, counts):
    # Stable sort: events with equal stamps keep their recorded order.
    events.sort(key=lambda e: e.stamp)
    return BagStream(path, odom_topic, tag_topic, events, counts)
