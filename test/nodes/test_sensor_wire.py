"""src/lab4/nodes/sensor_wire.py: the lockstep replies' bytes are genpy's, and read back the same.

Needs the package's generated messages (a built catkin workspace, sourced, as tools/test.sh does):
the tests add the workspace's lab4 to the sources' package path to find them."""
import io
import pkgutil

import numpy as np
import pytest

import lab4

lab4.__path__ = pkgutil.extend_path(lab4.__path__, 'lab4')
pytest.importorskip('lab4.msg', reason='no generated lab4 messages: build and source the catkin workspace')

import rospy
from geometry_msgs.msg import Point, Pose2D
from std_msgs.msg import Header

from lab4.maze.robot_api import RecognizedObject
from lab4.maze.robots import HAMBOT, ROSBOT
from lab4.maze.sim_robot import SimRobot
from lab4.maze.state_bytes import pack_state
from lab4.msg import SensorState
from lab4.nodes.maze_simulator import recognition_msgs
from lab4.nodes.sensor_wire import StepWire, TeleportWire
from lab4.srv import Step, Teleport


def states():
    """(pack_state arguments, the same state as a genpy SensorState) of simulated steps: with and
    without camera objects and lidar, both robots."""
    for world, model in (('task1', ROSBOT), ('task1', HAMBOT), ('task2', ROSBOT)):
        robot = SimRobot.from_world(world, start='cell:7', seed=3, noise='noisy', model=model)
        robot.set_left_motors_velocity(4.0)
        for _ in range(7):
            robot.step(robot.timestep)
        sim = robot.sim
        for lidar in (sim.lidar(), np.empty(0)):
            args = (sim.time, 'base_link', sim.steps, lidar, sim.compass(), sim.heading(), sim.encoders,
                    sim.distance_sensors(), sim.gps(), sim.pose, sim.recognitions(), sim.collisions, sim.ended)
            msg = SensorState(header=Header(stamp=rospy.Time.from_sec(sim.time), frame_id='base_link'),
                              step=sim.steps, lidar=list(lidar), compass=sim.compass(), heading=sim.heading(),
                              encoders=list(sim.encoders), distances=list(sim.distance_sensors()),
                              gps=Point(*sim.gps()), pose=Pose2D(*sim.pose),
                              recognitions=recognition_msgs(sim.recognitions()), collisions=sim.collisions,
                              ended=sim.ended)
            yield args, msg
    objects = [RecognizedObject(position=(1.5, -0.25, 0.1), size=(0.5, 4.5), position_on_image=(320, 200),
                                size_on_image=(40, 300), colors=(1.0, 0.0, 0.0), id=2)]
    yield ((12.5, 'base_link', 390, [0.5, np.inf], 271, 270.6, [1.0, 2.0], [], (0.1, 0.2, 0.3), (0.4, 0.5, 0.6),
            objects, 3, True),
           SensorState(header=Header(stamp=rospy.Time.from_sec(12.5), frame_id='base_link'), step=390,
                       lidar=[0.5, np.inf], compass=271, heading=270.6, encoders=[1.0, 2.0], distances=[],
                       gps=Point(0.1, 0.2, 0.3), pose=Pose2D(0.4, 0.5, 0.6), recognitions=recognition_msgs(objects),
                       collisions=3, ended=True))


CASES = list(states())


def genpy_bytes(msg):
    buff = io.BytesIO()
    msg.serialize(buff)
    return buff.getvalue()


@pytest.mark.parametrize('args, msg', CASES)
def test_packed_state_is_the_bytes_genpy_writes(args, msg):
    assert pack_state(*args) == genpy_bytes(msg)
    assert any(m.recognitions for _, m in CASES) and any(not len(m.lidar) for _, m in CASES)


@pytest.mark.parametrize('args, msg', CASES)
def test_reply_reads_back_what_genpy_wrote(args, msg):
    state = StepWire._response_class().deserialize(genpy_bytes(msg))
    assert state.header_stamp == (msg.header.stamp.secs, msg.header.stamp.nsecs) and state.frame_id == 'base_link'
    assert state.step == msg.step and state.compass == msg.compass and state.heading == msg.heading
    assert np.array_equal(state.lidar, msg.lidar) and state.lidar.dtype == np.float64
    assert state.encoders.tolist() == list(msg.encoders) and state.distances.tolist() == list(msg.distances)
    assert tuple(state.gps) == (msg.gps.x, msg.gps.y, msg.gps.z)
    assert tuple(state.pose) == (msg.pose.x, msg.pose.y, msg.pose.theta)
    assert [(tuple(o.position), tuple(o.size), tuple(o.position_on_image), tuple(o.size_on_image),
             tuple(o.colors), o.model, o.id) for o in state.recognitions] == \
        [((o.position.x, o.position.y, o.position.z), (o.size.x, o.size.y, o.size.z),
          tuple(o.position_on_image), tuple(o.size_on_image), tuple(o.colors), o.model, o.id)
         for o in msg.recognitions]
    assert state.collisions == msg.collisions and state.ended is bool(msg.ended)


def test_the_wire_services_are_the_generated_ones_on_the_wire():
    for wire, service in ((StepWire, Step), (TeleportWire, Teleport)):
        assert (wire._type, wire._md5sum) == (service._type, service._md5sum)
        assert wire._request_class is service._request_class
        reply, generated = wire._response_class, service._response_class
        assert (reply._type, reply._md5sum) == (generated._type, generated._md5sum)
    # A generated client reads a reply the simulator writes.
    args, msg = CASES[0]
    buff = io.BytesIO()
    StepWire._response_class(pack_state(*args)).serialize(buff)
    assert Step._response_class().deserialize(buff.getvalue()).state.lidar == tuple(msg.lidar)
