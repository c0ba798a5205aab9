"""The lockstep services' reply, a lab4/SensorState, packed and read without genpy message objects.

Every step call answers with the sensors of the step: genpy would build a SensorState (a Header, a
Time, a Point, a Pose2D, a RecognizedObject per landmark seen, each with keyword checks) on each
side only to walk it field by field into bytes and back. The bytes are packed and read by
lab4.maze.state_bytes (shared with the grader's pipe); on the wire they are the service's own
response type (its type name and md5), so any ROS client of `maze_sim/step` reads them with the
generated classes; test/nodes/test_sensor_wire.py checks the bytes against genpy's.
"""
import genpy

from lab4.maze.state_bytes import STATE_FIELDS, read_state
from lab4.srv import Step, Teleport


class SensorReply(genpy.Message):
    """A lockstep service's response on the wire: `serialize` writes the packed bytes it was made
    with (the simulator's side), `deserialize` reads the fields (the client's; lab4.maze.state_bytes'
    read_state). (A genpy.Message only because rospy's transports take nothing else.)"""
    __slots__ = ('data',) + STATE_FIELDS
    _has_header = False

    def __init__(self, data=b''):
        self.data = data

    def serialize(self, buff):
        buff.write(self.data)

    def deserialize(self, data):
        return read_state(data, self)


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
