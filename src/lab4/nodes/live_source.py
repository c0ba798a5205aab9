"""The live source of grid_localization (source:=topics): odometry and AprilTag detection arrays
from topics, made into the same events as a bag's (lab4.localization.bag_reader's odom_event and
tag_event: camera2Robot, the same skips and counts), in header-stamp order.

Subscriptions. `odom_topic` as nav_msgs/Odometry. `tag_topic` as rospy.AnyMsg, i.e. by
definition rather than by a compiled type: a publisher whose connection header carries the MD5
of lab4.bag's AprilTag array (lab4.localization.apriltag_msg: apriltags_ros/
AprilTagDetectionArray, 93c0a301ed9e6633dc34b8117d49ebd4) is decoded with the class built from
that definition, whatever its package is called (apriltags_ros, apriltag_ros, apriltags2_ros); a
publisher of another definition is named in one warning and its messages counted as skipped.

Queues. The callbacks only stamp each message with its arrival and append it to the inbox:
rospy's own queue is then never more than one socket read, so its queue_size stays None (a
bound there would drop messages without a word when the filter falls behind, and a dropped
detection changes the series). The inbox holds at most MOST_WAITING messages: a filter that
falls behind for good (a slow machine, a fine grid in global mode) would otherwise grow it until
the memory runs out. Beyond that the oldest waiting message is dropped, counted (`skipped`
'overflow', in summary()) and warned of at the 1st, 10th, 100th... drop. The loop's thread decodes the inbox
into the reorder buffer (lab4.nodes.reorder_buffer), which holds each event until a message
stamped `reorder_delay` later has arrived, or until none has arrived for `reorder_delay` of ROS
time (the stream paused or ended; /clock under /use_sim_time); the events come out in header
stamp order, as the bag reader sorts them; a message moves that watermark SETTLE s of wall
time after its arrival, so that one topic's thread running late under load (at a 30x play,
0.5 s of the bag is 17 ms) does not put its messages out of order. How deep the inbox and the
buffer got, how many events came late, how long each message took and the gaps between
arrivals are in summary(). What the run keeps of them, and of the odometry for the end-of-run
plot, is bounded (lab4.common.bounded_record: their distributions as bucket counts, the
odometry evenly thinned), whatever the run's length: keeping every one cost about 200 MB after
8 hours at 30 Hz.
"""
import threading
import time
from collections import deque

import rospy
from genpy import DeserializationError
from nav_msgs.msg import Odometry

from lab4.common.bounded_record import CAPACITY, Quantiles, SortedGaps, Thinned
from lab4.localization import apriltag_msg
from lab4.localization.bag_reader import new_counts, odom_event, tag_event
from lab4.localization.trajectory_score import odometry_poses
from lab4.nodes.reorder_buffer import ReorderBuffer

ODOM, TAGS = 'odom', 'tags'
# How often (s, wall) the loop wakes while no message comes: to serve initialpose and
# global_localization, and to see the shutdown or the player's end.
IDLE = 0.05
# How long (s, wall) after its arrival a message moves the reorder buffer's watermark: the
# topics' threads can be that far apart under load (lab4.nodes.reorder_buffer).
SETTLE = 0.05
# The stream is quiet (what the buffer holds is released) once no message has arrived for
# reorder_delay of ROS time and QUIET s of wall time: a 30x play delivers in bursts further
# apart than its 0.5 s of bag time.
QUIET = 0.2
DEFAULT_FRAMES = ('odom', 'base_footprint')
# The most messages the inbox holds (see Queues above): over 5 minutes of lab4.bag's 34 messages a
# second, some 20 MB of messages.
MOST_WAITING = 10000
# The most odometry poses kept for the end-of-run plot (evenly thinned beyond: the plot reads
# them at the steps' stamps): a few MB.
ODOMETRY_KEPT = CAPACITY


def _percentiles(quantiles, low, high, scale=1e3):
    """The `low` and `high` percentiles of `quantiles` (a Quantiles) x `scale` (ms)."""
    return quantiles.percentile(low) * scale, quantiles.percentile(high) * scale


class LiveSource(object):
    """Subscribes at once; events() yields the events in stamp order.

    `odom_frame_id`, `base_frame_id`: amcl's parameters; empty: the /odom messages' frames.
    `player`: a lab4.nodes.bag_player.BagPlayer whose end ends the run, or None (the run ends
    at shutdown)."""

    def __init__(self, odom_topic, tag_topic, reorder_delay, odom_frame_id='', base_frame_id='',
                 warn=None, player=None):
        self.odom_topic = odom_topic
        self.tag_topic = tag_topic
        self.buffer = ReorderBuffer(reorder_delay, SETTLE)
        self.delay = reorder_delay
        self.frame_ids = (odom_frame_id, base_frame_id)
        self.warn = warn or (lambda message: None)
        self.player = player
        self.counts = new_counts()
        self.skipped = dict(foreign=0, malformed=0, overflow=0)
        self._dropping = threading.Lock()
        # The drop count at which the next warning comes: 1, 10, 100...
        self._next_warning = 1
        self.seq_gaps = 0
        self.interrupted = False
        self._seen_frames = ('', '')
        self._warned = set()
        self._last_seq = {}
        self._odometry = Thinned(ODOMETRY_KEPT)
        self._inbox = deque()
        self._wake = threading.Event()
        self._last_arrival = 0.0
        self._last_wall = 0.0
        self._most_waiting = 0
        # Per message: the gaps between arrivals (perf_counter) and the processing seconds; per
        # event: latency; each kept as its distribution.
        self._gaps = SortedGaps()
        self._seconds = Quantiles()
        self._latency = Quantiles()
        self._array_class = apriltag_msg.detection_array_class()[0]
        # tcp_nodelay: Nagle's algorithm would hold small messages back for tens of ms.
        rospy.Subscriber(odom_topic, Odometry, self._arrive, ODOM, tcp_nodelay=True)
        rospy.Subscriber(tag_topic, rospy.AnyMsg, self._arrive, TAGS, tcp_nodelay=True)

    def _arrive(self, msg, kind):
        """rospy's threads: stamp and queue, nothing else (but the oldest waiting message
        dropped and counted when the inbox is full)."""
        if len(self._inbox) >= MOST_WAITING:
            with self._dropping:
                try:
                    self._inbox.popleft()
                    self.skipped['overflow'] += 1
                except IndexError:
                    # The loop emptied it meanwhile.
                    pass
        self._inbox.append((kind, msg, time.perf_counter()))
        self._last_arrival = rospy.get_time()
        self._last_wall = time.perf_counter()
        self._wake.set()

    def received(self):
        """Messages received so far (decoded or skipped)."""
        return self.counts['odom'] + self.counts['tag_arrays'] + sum(self.skipped.values())

    def frames(self):
        """(odom, base) frame names: ~odom_frame_id / ~base_frame_id, else the latest /odom
        message's header.frame_id / child_frame_id, else odom / base_footprint."""
        return tuple(given or seen.lstrip('/') or default for given, seen, default in
                     zip(self.frame_ids, self._seen_frames, DEFAULT_FRAMES))

    def events(self):
        """The events in header-stamp order as they are released, and None whenever the loop
        waited IDLE s for messages; ends at shutdown or at the player's end, once every message
        received has been processed (`interrupted` set when the node shut down before the
        player ended)."""
        while True:
            finishing = self._finishing()
            self._wake.clear()
            self._take()
            if finishing or self._quiet():
                ready = self.buffer.pop_all()
            else:
                ready = self.buffer.pop_ready(time.perf_counter())
            for event, arrival, decoding in ready:
                started = time.perf_counter()
                yield event
                done = time.perf_counter()
                self._seconds.add(decoding + done - started)
                self._latency.add(done - arrival)
            if finishing and not self._inbox and not len(self.buffer):
                return
            if not ready:
                self._wake.wait(IDLE)
                yield None

    def _finishing(self):
        if rospy.is_shutdown():
            # Cut short unless everything played had arrived: Ctrl-C in a terminal also stops
            # rosbag play, which may have exited before the node saw its shutdown.
            self.interrupted = self.player is not None and not self.player.finished(self.received())
            return True
        return self.player is not None and self.player.finished(self.received())

    def _quiet(self):
        """Nothing arrived for reorder_delay of ROS time (not before a first /clock) and QUIET
        of wall time."""
        return (len(self.buffer) > 0 and self._last_arrival > 0
                and rospy.get_time() - self._last_arrival >= self.delay
                and time.perf_counter() - self._last_wall >= QUIET)

    def _take(self):
        """Decode what waits in the inbox into the reorder buffer (and warn of the messages
        dropped from it, at the 1st, 10th, 100th... since the start)."""
        self._most_waiting = max(self._most_waiting, len(self._inbox))
        dropped = self.skipped['overflow']
        if dropped >= self._next_warning:
            while self._next_warning <= dropped:
                self._next_warning *= 10
            self.warn('the filter falls behind the messages: %d dropped so far, the oldest of '
                      'the %d waiting each time (the series then differs from a bag run of the '
                      'same messages)' % (dropped, MOST_WAITING))
        while self._inbox:
            kind, msg, arrival = self._inbox.popleft()
            self._gaps.add(arrival)
            started = time.perf_counter()
            event = self._odometry_event(msg) if kind == ODOM else self._tag_event(msg)
            decoding = time.perf_counter() - started
            if event is None:
                self._seconds.add(decoding)
            else:
                self.buffer.push(event.stamp, (event, arrival, decoding), arrival)

    def _odometry_event(self, msg):
        self._seen_frames = (msg.header.frame_id, msg.child_frame_id)
        base = self.frame_ids[1]
        if base and msg.child_frame_id.lstrip('/') != base:
            self._warn_once('base', '%s is the odometry of %s, not of ~base_frame_id %s: the '
                            "estimate is the pose of the odometry's frame"
                            % (self.odom_topic, msg.child_frame_id, base))
        caller = msg._connection_header.get('callerid', '') if msg._connection_header else ''
        last = self._last_seq.get(caller)
        if last is not None and msg.header.seq > last + 1:
            self.seq_gaps += msg.header.seq - last - 1
        self._last_seq[caller] = msg.header.seq
        event = odom_event(msg, self.counts)
        if event is not None:
            self._odometry.add(event)
        return event

    def _tag_event(self, msg):
        header = msg._connection_header or {}
        md5 = header.get('md5sum')
        if md5 not in (apriltag_msg.MD5SUM, '*'):
            self.skipped['foreign'] += 1
            self._warn_once(('type', header.get('callerid'), md5),
                            '%s from %s is %s (md5 %s), not the AprilTag array of lab4.bag '
                            '(%s, md5 %s): its messages are skipped and counted'
                            % (self.tag_topic, header.get('callerid'), header.get('type'), md5,
                               apriltag_msg.TYPE, apriltag_msg.MD5SUM))
            return None
        try:
            array = self._array_class().deserialize(msg._buff)
        except (DeserializationError, ValueError, TypeError) as err:
            self.skipped['malformed'] += 1
            self._warn_once(('malformed', header.get('callerid')),
                            'a %s message from %s does not decode (%s): skipped and counted'
                            % (self.tag_topic, header.get('callerid'), err))
            return None
        return tag_event(array, self.counts)

    def _warn_once(self, key, message):
        if key not in self._warned:
            self._warned.add(key)
            self.warn(message)

    def odometry(self):
        """The odometry poses of the run (trajectory_score.odometry_poses) for its plot, evenly
        thinned to at most ODOMETRY_KEPT (the first and the latest kept)."""
        return odometry_poses(self._odometry.items())

    def summary(self):
        """One '#' line: what arrived, what was skipped or late, how deep the queues got, the
        processing time per message next to the gaps between arrivals, and the latency."""
        c = self.counts
        processing = _percentiles(self._seconds, 50, 99)
        gap = _percentiles(self._gaps.finished(), 50, 1)
        latency = _percentiles(self._latency, 50, 99)
        values = ((c['odom'], self.odom_topic, self.seq_gaps, c['tag_arrays'], self.tag_topic,
                   c['empty_tag_arrays'], self.skipped['foreign'], self.skipped['malformed'],
                   self.buffer.late, self.delay, self.buffer.most_held, self._most_waiting,
                   self.skipped['overflow'])
                  + processing + gap + latency)
        return ('# live: received %d %s messages (%d seq gaps) and %d %s arrays (%d empty, %d '
                'of another type, %d malformed); %d events late for the %.2f s reorder buffer, '
                'at most %d held and %d waiting (%d dropped); processing median %.2f ms p99 '
                '%.2f ms per message, gaps between messages median %.1f ms p1 %.2f ms; arrival '
                'to processed median %.0f ms p99 %.0f ms' % values)
