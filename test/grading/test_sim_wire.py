"""lab4.grading.sim_wire and sim_host: a PipeRobot driven over a socketpair against the trusted
side's Host reads what a SimRobot in the same world, start and seed reads, and the truth is
counted on the trusted side only."""
import socket
import threading

import numpy as np
import pytest

from lab4.grading.sim_host import Host
from lab4.grading.sim_wire import Link, PipeRobot, Reader, read_request, reply
from lab4.maze.robots import HAMBOT, ROSBOT
from lab4.maze.sim_robot import SimRobot


class Record(object):
    """The parts of sim_host.RunRecord a Host uses: the watch and the printed text."""

    def __init__(self):
        self.times, self.text = [], b''

    def watch(self, session):
        self.times.append(session.time())


def serve(host, sock):
    reader = Reader(sock)
    while True:
        message = read_request(reader, 1 << 20)
        if message is None:
            return
        kind, text, body = message
        host.record.text += text
        reply(sock, host.answer(kind, body))


@pytest.fixture
def pipe():
    """(PipeRobot factory, Host) over a socketpair, the host answering in a thread."""
    ours, theirs = socket.socketpair()
    spec = {'world': 'task1', 'start': 'index:6', 'seed': 4, 'noise': 'default', 'max_time': 60.0}
    record = Record()
    host = Host(spec, record)
    thread = threading.Thread(target=serve, args=(host, theirs), daemon=True)
    thread.start()
    link = Link(ours.detach())
    yield link, host
    link.sock.close()
    thread.join(5)
    theirs.close()


@pytest.mark.parametrize('model', [ROSBOT, HAMBOT])
def test_a_pipe_robot_reads_what_the_simulator_reads(pipe, model):
    link, host = pipe
    robot = PipeRobot(link, model)
    robot.set_left_motors_velocity(5.0)
    robot.set_right_motors_velocity(3.0)
    robot.open(1)
    twin = SimRobot.from_world('task1', start='index:6', seed=4, model=model)
    twin.set_left_motors_velocity(5.0)
    twin.set_right_motors_velocity(3.0)
    twin.step(32)
    for k in range(40):
        if k % 3 == 0:      # the lidar read now and then: the replies leave it out between
            assert np.array_equal(robot.get_lidar_range_image(), twin.get_lidar_range_image())
        assert robot.get_encoder_readings() == twin.get_encoder_readings()
        assert robot.get_heading() == twin.get_heading() and robot.get_time() == twin.get_time()
        assert [o.id for o in robot.get_recognition_objects()] == [o.id for o in twin.get_recognition_objects()]
        assert robot.get_yaw() == twin.get_pose()[2]
        assert robot.step(64) == twin.step(64) == 0
    assert robot.get_gps() == tuple(twin.get_gps()) and tuple(robot.get_pose()) == tuple(twin.get_pose())
    assert np.isnan(robot.state.gps.x) and np.isnan(robot.state.pose.x)      # the replies hold no truth
    assert dict(host.session.truth_reads) == {'gps': 1, 'supervisor pose': 1}
    assert host.record.times[0] == pytest.approx(0.032) and len(host.record.times) == 41


def test_teleports_keep_what_is_not_given_and_text_goes_with_the_next_request(pipe):
    link, host = pipe
    robot = PipeRobot(link, ROSBOT)
    robot.open(0)
    start = host.session.robot.get_pose()
    link.text.append('cell 7\n')
    robot.teleport_keeping(None, None, 1.0)
    assert tuple(host.session.robot.get_pose()) == pytest.approx((start.x, start.y, 1.0))
    assert robot.get_yaw() == pytest.approx(1.0) and host.record.text == b'cell 7\n'
    robot.teleport_keeping(0.5, None, None)
    assert tuple(host.session.robot.get_pose()) == pytest.approx((0.5, start.y, 1.0))
    robot.go_to_start()
    assert tuple(robot.read_truth('starting position')) == pytest.approx(tuple(start))
    assert tuple(host.session.robot.get_pose()) == pytest.approx(tuple(start))
    assert dict(host.session.truth_reads) == {'starting position': 1}
