"""The lockstep services' reply, a lab4/SensorState, packed and read without genpy message objects.

Every step call answers with the sensors of the step: genpy would build a SensorState (a Header, a
Time, a Point, a Pose2D, a RecognizedObject per landmark seen, each with keyword checks) on each
side only to walk it field by field into bytes and back. Here the simulator packs the state
straight from the simulation into the same bytes (a handful of struct calls and the arrays' own
bytes), and the client reads them into numpy arrays and small named tuples. On the wire it is the
service's own response type (its type name and md5), so any ROS client of `maze_sim/step` reads
it with the generated classes; test/nodes/test_sensor_wire.py checks the bytes against genpy's.
"""
import struct
from collections import namedtuple

import genpy
import numpy as np

from lab4.srv import Step, Teleport

Point3 = namedtuple('Point3', 'x y z')
Pose2 = namedtuple('Pose2', 'x y theta')
Recognition = namedtuple('Recognition', 'position size position_on_image size_on_image colors model id')
"""A lab4/RecognizedObject: position, size Point3 (size: diameter, diameter, height)."""

_HEADER = struct.Struct('<3II')         # seq, stamp secs, nsecs, frame_id length
_U32 = struct.Struct('<I')
_COMPASS = struct.Struct('<id')         # compass, heading
_PLACES = struct.Struct('<6d')          # gps x y z, pose x y theta
_OBJECT = struct.Struct('<6d2i2i3d')    # position, size, position_on_image, size_on_image, colors
_TAIL = struct.Struct('<IB')            # collisions, ended
_ID = struct.Struct('<i')
MODEL = b'landmark'                     # every object the simulated camera recognises


def _array(values):
    """The uint32 length and little-endian float64 bytes of a float64[] field."""
    values = np.ascontiguousarray(values, dtype='<f8')
    return _U32.pack(values.size) + values.tobytes()


def pack_state(stamp_secs, frame_id, step, lidar, compass, heading, encoders, distances, gps, pose,
               recognitions, collisions, ended):
    """The wire bytes of a SensorState (header seq 0): stamp_secs the header stamp in seconds (as
    rospy.Time.from_sec takes it), recognitions lab4.maze.robot_api.RecognizedObject's."""
    secs = int(stamp_secs)
    frame = frame_id.encode('utf-8')
    parts = [_HEADER.pack(0, secs, int((stamp_secs - secs) * 1000000000), len(frame)), frame,
             _U32.pack(step), _array(lidar), _COMPASS.pack(compass, heading), _array(encoders),
             _array(distances), _PLACES.pack(gps[0], gps[1], gps[2], pose[0], pose[1], pose[2]),
             _U32.pack(len(recognitions))]
    for o in recognitions:
        # Webots' size is (width, height); the message holds diameter, diameter, height.
        parts += [_OBJECT.pack(*o.position, o.size[0], o.size[0], o.size[1], *o.position_on_image,
                               *o.size_on_image, *o.colors), _U32.pack(len(MODEL)), MODEL, _ID.pack(o.id)]
    parts.append(_TAIL.pack(collisions, ended))
    return b''.join(parts)


class SensorReply(genpy.Message):
    """A lockstep service's response on the wire: `serialize` writes the packed bytes it was made
    with (the simulator's side), `deserialize` reads the fields (the client's): header_stamp (secs,
    nsecs), frame_id, step, lidar, encoders and distances (read-only float64 arrays), compass,
    heading, gps (Point3), pose (Pose2), recognitions (Recognition's), collisions, ended. (A
    genpy.Message only because rospy's transports take nothing else.)"""
    __slots__ = ('data', 'header_stamp', 'frame_id', 'step', 'lidar', 'compass', 'heading', 'encoders',
                 'distances', 'gps', 'pose', 'recognitions', 'collisions', 'ended')
    _has_header = False

    def __init__(self, data=b''):
        self.data = data

    def serialize(self, buff):
        buff.write(self.data)

    def deserialize(self, data):
        _, secs, nsecs, length = _HEADER.unpack_from(data, 0)
        pos = _HEADER.size
        self.header_stamp, self.frame_id = (secs, nsecs), data[pos:pos + length].decode('utf-8')
        pos += length
        self.step, = _U32.unpack_from(data, pos)
        self.lidar, pos = _read_array(data, pos + 4)
        self.compass, self.heading = _COMPASS.unpack_from(data, pos)
        self.encoders, pos = _read_array(data, pos + _COMPASS.size)
        self.distances, pos = _read_array(data, pos)
        places = _PLACES.unpack_from(data, pos)
        self.gps, self.pose = Point3(*places[:3]), Pose2(*places[3:])
        count, = _U32.unpack_from(data, pos + _PLACES.size)
        pos += _PLACES.size + 4
        self.recognitions = []
        for _ in range(count):
            v = _OBJECT.unpack_from(data, pos)
            pos += _OBJECT.size
            length, = _U32.unpack_from(data, pos)
            model = data[pos + 4:pos + 4 + length].decode('utf-8')
            ident, = _ID.unpack_from(data, pos + 4 + length)
            pos += 8 + length
            self.recognitions.append(Recognition(Point3(*v[0:3]), Point3(*v[3:6]), v[6:8], v[8:10], v[10:13],
                                                 model, ident))
        self.collisions, ended = _TAIL.unpack_from(data, pos)
        self.ended = bool(ended)
        return self


def _read_array(data, pos):
    """(float64 array, position after it) of the float64[] field at `pos`."""
    n, = _U32.unpack_from(data, pos)
    return np.frombuffer(data, dtype='<f8', count=n, offset=pos + 4), pos + 4 + 8 * n


def wire_service(service):
    """`service` (Step or Teleport, generated) with its response read and written as a SensorReply."""
    response = service._response_class
    reply = type(response.__name__ + 'Wire', (SensorReply,), {
        '__slots__': (), '_type': response._type, '_md5sum': response._md5sum,
        '_full_text': response._full_text, '_slot_types': response._slot_types})
    return type(service.__name__ + 'Wire', (object,), {
        '_type': service._type, '_md5sum': service._md5sum, '_request_class': service._request_class,
        '_response_class': reply})


StepWire, TeleportWire = wire_service(Step), wire_service(Teleport)
