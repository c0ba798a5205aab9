"""The pipe between a sandboxed controller and the grader's trusted simulator (lab4.grading.sim_host):
the lockstep protocol of the simulator node (lab4.maze.lockstep_robot) over a socketpair instead of
ROS services.

Every request is one message: a header (kind, text length, body length), the text the controller
printed on stdout since the request before (the simulator side stamps its lines with its own clock
and cell), then the body. A step's request carries the wheel velocities and the omit bits as bytes;
its reply is the step's packed SensorState (lab4.maze.state_bytes), whose GPS and position are NaN:
the truth comes only from a request of its own (TRUTH), which the simulator side counts. The
controller side is `PipeRobot`, the backend (`PipeBackend`) of the FAIRIS session in the sandbox;
every request but FINISH has one reply, its length first.
"""
import json
import math
import socket
import struct

import numpy as np

from lab4.fairis.session import RunAborted
from lab4.maze.lockstep_robot import LockstepRobot
from lab4.maze.state_bytes import STATE_FIELDS, read_state
from lab4.maze.world import StartPose

START, STEP, TELEPORT, TRUTH, GO_TO_START, FINISH = range(1, 7)
KINDS = {START: 'start', STEP: 'step', TELEPORT: 'teleport', TRUTH: 'truth', GO_TO_START: 'go to start',
         FINISH: 'finish'}
TRUTH_KINDS = ('gps', 'supervisor pose', 'starting position')
HEADER = struct.Struct('<BII')          # kind, text bytes, body bytes
LENGTH = struct.Struct('<I')            # a reply's length
STARTING = struct.Struct('<IH')         # START: steps already done standing still, wheels; then the model's name
STEPPING = struct.Struct('<IB')         # STEP: steps (0: read only), omit bits; then the wheels (float64)
PLACE = struct.Struct('<3d')            # TELEPORT x, y, theta (NaN: keep); TRUTH's reply
MAX_BODY = 64 * 1024                    # bytes: more is not this protocol
RECV_BYTES = 64 * 1024                  # bytes asked of one recv
CONTROLLER_STATUSES = ('ok', 'error', 'exit', 'memory', 'output', 'stopped')    # what a FINISH may say
FRAME_ID = 'base_link'


class ProtocolError(Exception):
    """Bytes on the pipe that are not this protocol (a controller's process wrote them)."""


class Reader(object):
    """A socket's bytes, read in large pieces: a message mostly arrives whole, in one recv."""

    def __init__(self, sock):
        self.sock, self.buffer = sock, bytearray()

    def take(self, n):
        """The next `n` bytes, or None at the socket's end (the other side is gone)."""
        while len(self.buffer) < n:
            piece = self.sock.recv(max(RECV_BYTES, n - len(self.buffer)))
            if not piece:
                return None
            self.buffer += piece
        data = bytes(self.buffer[:n])
        del self.buffer[:n]
        return data


def request(kind, text=b'', body=b''):
    return HEADER.pack(kind, len(text), len(body)) + text + body


class Link(object):
    """The controller side's end of the pipe: the stdout text waiting to go with the next request."""

    def __init__(self, fd):
        self.sock = socket.socket(fileno=fd)
        self.reader = Reader(self.sock)
        self.text = []

    def send(self, kind, body=b''):
        text, self.text = ''.join(self.text).encode('utf-8', 'replace'), []
        self.sock.sendall(request(kind, text, body))

    def call(self, kind, body=b''):
        """Send a request; its reply's bytes, or None when the simulator side has gone."""
        try:
            self.send(kind, body)
            head = self.reader.take(LENGTH.size)
            return head and self.reader.take(LENGTH.unpack(head)[0])
        except OSError:
            return None

    def finish(self, status, detail, outcome):
        """The controller's own account of how it ended, with its last text; no reply."""
        try:
            self.send(FINISH, json.dumps({'status': status, 'detail': detail, 'outcome': outcome}).encode()[:MAX_BODY])
        except OSError:
            pass


class PipeState(object):
    """One reply's sensors (lab4.maze.state_bytes.read_state fills it)."""
    __slots__ = STATE_FIELDS


class PipeRobot(LockstepRobot):
    """The robot of a sandboxed run, simulated on the other side of `link`."""

    def __init__(self, link, model):
        self.link, self.model = link, model
        self.start(None)

    def open(self, steps_before):
        """Make the robot on the simulator side, after `steps_before` steps standing still (the
        FAIRIS session's pending steps), with the wheels set so far."""
        body = STARTING.pack(steps_before, self.wheels.size) + self._wheel_bytes() + self.model.name.encode()
        self.state = self._state(self.link.call(START, body))

    def _wheel_bytes(self):
        return np.ascontiguousarray(self.wheels, dtype='<f8').tobytes()

    def _state(self, data):
        if data is None:
            raise RunAborted("the grader's simulator has gone")
        return read_state(data, PipeState())

    def exchange(self, wheels, omit, steps):
        data = self.link.call(STEP, STEPPING.pack(steps, omit) + self._wheel_bytes())
        return None if data is None else self._state(data)

    def teleport_exchange(self, x, y, theta):
        data = self.link.call(TELEPORT, PLACE.pack(*(math.nan if v is None else v for v in (x, y, theta))))
        return None if data is None else self._state(data)

    def teleport_keeping(self, x, y, theta):
        """The simulator side keeps what is None (its pose, which this side does not know)."""
        self._teleported(self.teleport_exchange(x, y, theta))

    def go_to_start(self):
        self._teleported(self._state(self.link.call(GO_TO_START)))

    def read_truth(self, kind):
        """A read of the truth (TRUTH_KINDS), counted by the simulator side."""
        data = self.link.call(TRUTH, bytes([TRUTH_KINDS.index(kind)]))
        if data is None or len(data) != PLACE.size:
            raise RunAborted("the grader's simulator has gone")
        values = PLACE.unpack(data)
        return values if kind == 'gps' else StartPose(*values)

    def get_gps(self):
        return self.read_truth('gps')

    def get_pose(self):
        return self.read_truth('supervisor pose')

    def get_yaw(self):
        return self.state.pose.theta


class PipeBackend(object):
    """The FAIRIS session's backend in the sandbox: the robot is simulated, and the run recorded, on
    the other side of the pipe (Session.remote)."""
    remote_record = True
    label = "over the grader's trusted simulator"

    def __init__(self, link):
        self.link = link

    def __call__(self, world_ref, world, model, pose, options):
        return PipeRobot(self.link, model)


def read_request(reader, max_text):
    """(kind, text bytes, body bytes) of the next request of a Reader (the simulator side), None
    at its end; ProtocolError for bytes that are not a request."""
    head = reader.take(HEADER.size)
    if head is None:
        return None
    kind, n_text, n_body = HEADER.unpack(head)
    if kind not in KINDS or n_body > MAX_BODY or n_text > max_text:
        raise ProtocolError('a request of kind %d with %d bytes of text and %d of body' % (kind, n_text, n_body))
    data = reader.take(n_text + n_body)
    if data is None:
        raise ProtocolError('a %s request cut short' % KINDS[kind])
    return kind, data[:n_text], data[n_text:]


def reply(sock, data):
    sock.sendall(LENGTH.pack(len(data)) + data)
