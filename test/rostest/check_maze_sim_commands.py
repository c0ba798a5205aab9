#!/usr/bin/env python3
"""rostest: the free-running simulator obeys its command topics (no step service call). Equal
per-side wheel speeds drive straight (GPS distance = wheel angle x radius), opposite ones spin in
place (the compass turns by the wheel angles); a Twist on cmd_vel becomes the documented wheel
speeds and motion; a command above 26 rad/s is clamped and logged.

The JointState of every step carries the wheel speeds that step used, so each check compares the
first and the last published step that used the command: every step between them used it too,
however many steps the command happened to last."""
import math
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import Twist, Vector3
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from lab4.maze.robots import ROSBOT
from lab4.maze.simulation import STEP_SECONDS
from lab4.msg import SensorState

WAIT = 10.0          # wall s for a command to show in the published steps
DRIVE_STEPS = 12     # steps a command runs before the checker stops it
STOPPED = (0.0,) * 4


def wrap_degrees(a):
    return (a + 180.0) % 360.0 - 180.0


def centre(state):
    """Robot centre, the true pose the node reports, checked against the GPS 2 cm ahead of it."""
    pose = state.pose
    np.testing.assert_allclose([state.gps.x, state.gps.y],
                               [pose.x + 0.02 * math.cos(pose.theta), pose.y + 0.02 * math.sin(pose.theta)], atol=1e-12)
    return np.array([pose.x, pose.y])


def seconds(first, last):
    """Simulated time between two steps, from their step counts (the stamps are rounded to ns)."""
    return (last.step - first.step) * STEP_SECONDS


def is_velocity(expected):
    return lambda velocity: np.allclose(velocity, expected, rtol=0, atol=1e-12)


class Steps(object):
    """Published steps: each SensorState with the wheel speeds of its step (JointState of the same
    stamp), and the simulator's warnings."""

    def __init__(self):
        self.cond = threading.Condition()
        self.velocity = {}
        self.states = []
        self.warnings = []
        rospy.Subscriber('wheel_encoders', JointState, self._on_joints, queue_size=1000)
        rospy.Subscriber('sensor_state', SensorState, self._on_state, queue_size=1000)
        rospy.Subscriber('/rosout', Log, self._on_log, queue_size=100)

    def _on_joints(self, msg):
        with self.cond:
            self.velocity[msg.header.stamp] = tuple(msg.velocity)
            self.cond.notify_all()

    def _on_state(self, msg):
        with self.cond:
            self.states.append(msg)
            self.cond.notify_all()

    def _on_log(self, msg):
        if msg.level == Log.WARN and msg.name.endswith('maze_sim'):
            with self.cond:
                self.warnings.append(msg.msg)
                self.cond.notify_all()

    def mark(self):
        with self.cond:
            return len(self.states)

    def matching(self, predicate, since):
        """States from index `since` on whose step used wheel speeds satisfying `predicate`."""
        return [s for s in self.states[since:]
                if s.header.stamp in self.velocity and predicate(self.velocity[s.header.stamp])]

    def wait_for(self, predicate, since, count=1):
        with self.cond:
            ok = self.cond.wait_for(lambda: len(self.matching(predicate, since)) >= count, WAIT)
            found = self.matching(predicate, since)
        assert ok, 'not %d published steps with the commanded wheel speeds within %g s' % (count, WAIT)
        return found

    def wait_for_warning(self, text):
        with self.cond:
            self.cond.wait_for(lambda: any(text in w for w in self.warnings), WAIT)
            return list(self.warnings)


class TestMazeSimCommands(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.log = Steps()
        cls.left = rospy.Publisher('left_motors_velocity', Float64, queue_size=10)
        cls.right = rospy.Publisher('right_motors_velocity', Float64, queue_size=10)
        cls.twist = rospy.Publisher('cmd_vel', Twist, queue_size=10)
        for pub in (cls.left, cls.right, cls.twist):
            cls.wait_for_subscriber(pub)
        cls.log.wait_for(is_velocity(STOPPED), 0)

    @staticmethod
    def wait_for_subscriber(pub):
        for _ in range(int(WAIT / 0.05)):
            if pub.get_num_connections():
                return
            time.sleep(0.05)                 # wall time: simulated time may stand still
        raise AssertionError('the simulator does not subscribe to %s' % pub.resolved_name)

    def sides(self, left, right):
        self.left.publish(Float64(left))
        self.right.publish(Float64(right))

    def drive(self, command, predicate, stop):
        """Run `command` for DRIVE_STEPS steps, then `stop`; the first and the last step that used
        speeds satisfying `predicate`, and their wheel speeds."""
        since = self.log.mark()
        command()
        self.log.wait_for(predicate, since, DRIVE_STEPS)
        stop()
        self.log.wait_for(is_velocity(STOPPED), self.log.mark())
        with self.log.cond:
            driven = self.log.matching(predicate, since)
        first, last = driven[0], driven[-1]
        self.assertEqual(last.collisions, first.collisions, 'the robot hit something')
        return first, last, self.log.velocity[last.header.stamp]

    def assert_encoder_rate(self, first, last, velocity):
        dt = seconds(first, last)
        self.assertGreater(dt, 0)
        np.testing.assert_allclose(np.subtract(last.encoders, first.encoders) / dt, velocity, rtol=0, atol=1e-9)

    def test_1_equal_sides_drive_straight(self):
        first, last, _ = self.drive(lambda: self.sides(2.0, 2.0), is_velocity([2.0] * 4), lambda: self.sides(0, 0))
        self.assert_encoder_rate(first, last, [2.0] * 4)
        wheel = last.encoders[0] - first.encoders[0]
        self.assertGreater(wheel, 0)
        self.assertEqual(last.compass, first.compass)
        moved = np.array([last.gps.x - first.gps.x, last.gps.y - first.gps.y])
        self.assertAlmostEqual(np.linalg.norm(moved), wheel * ROSBOT.wheel_radius, places=9)
        # Forward along the heading (the two sides' first commands may have turned it a little).
        heading = math.radians(first.compass)
        np.testing.assert_allclose(moved, wheel * ROSBOT.wheel_radius * np.array([math.cos(heading), math.sin(heading)]),
                                   atol=wheel * ROSBOT.wheel_radius * math.radians(0.5))

    def test_2_opposite_sides_spin_in_place(self):
        first, last, _ = self.drive(lambda: self.sides(3.0, -3.0), is_velocity([3.0, -3.0] * 2),
                                    lambda: self.sides(0, 0))
        self.assert_encoder_rate(first, last, [3.0, -3.0] * 2)
        wheel = np.subtract(last.encoders, first.encoders)
        turn = math.degrees(ROSBOT.wheel_radius * (wheel[1] - wheel[0]) / ROSBOT.axle_length)   # clockwise: negative
        self.assertLess(turn, -5.0)
        # Each compass reading is rounded to a whole degree: together at most 1 degree off.
        self.assertLessEqual(abs(wrap_degrees(last.compass - first.compass - turn)), 1.0)
        np.testing.assert_allclose(centre(last), centre(first), atol=5e-4)
        self.drive(lambda: self.sides(-3.0, 3.0), is_velocity([-3.0, 3.0] * 2), lambda: self.sides(0, 0))

    def test_3_twist_gives_the_documented_wheel_speeds(self):
        v, w = -0.05, 0.4                                             # backwards, turning left

        def documented(velocity):
            wl, wr = velocity[0], velocity[1]
            return (tuple(velocity[2:]) == tuple(velocity[:2]) and abs(ROSBOT.wheel_radius * (wl + wr) / 2 - v) < 1e-12
                    and abs(ROSBOT.wheel_radius * (wr - wl) / ROSBOT.axle_length - w) < 1e-12)

        first, last, velocity = self.drive(lambda: self.twist.publish(Twist(linear=Vector3(v, 0, 0),
                                                                            angular=Vector3(0, 0, w))),
                                           documented, lambda: self.twist.publish(Twist()))
        self.assert_encoder_rate(first, last, velocity)
        turn = w * seconds(first, last)
        self.assertGreater(math.degrees(turn), 5.0)
        self.assertLessEqual(abs(wrap_degrees(last.compass - first.compass - math.degrees(turn))), 1.0)
        # The centre follows the arc of radius |v / w|: a chord of 2 |v / w| sin(turn / 2), behind it.
        moved = centre(last) - centre(first)
        self.assertAlmostEqual(np.linalg.norm(moved), 2 * abs(v / w) * math.sin(turn / 2), places=3)
        heading = math.radians(first.compass) + turn / 2              # a chord's direction: the mean heading
        self.assertLess(moved @ [math.cos(heading), math.sin(heading)], 0.0)

    def test_4_above_the_limit_is_clamped_and_logged(self):
        limit = ROSBOT.max_wheel_velocity
        clamped = [limit, -limit] * 2
        first, last, _ = self.drive(lambda: self.sides(40.0, -40.0), is_velocity(clamped), lambda: self.sides(0, 0))
        self.assert_encoder_rate(first, last, clamped)
        # No published step of the whole run turned a wheel faster than the limit.
        states = list(self.log.states)
        for a, b in zip(states, states[1:]):
            rate = np.abs(np.subtract(b.encoders, a.encoders)) / seconds(a, b)
            self.assertLessEqual(rate.max(), limit + 1e-9)
        warnings = self.log.wait_for_warning('clamped')
        self.assertTrue(any('clamped' in w for w in warnings), warnings)


if __name__ == '__main__':
    rospy.init_node('check_maze_sim_commands')
    rostest.rosrun('lab4', 'maze_sim_topic_commands', TestMazeSimCommands)
