"""The FAIRIS-like robot interface every maze controller is written against.

Two implementations stand behind it: an in-process one over the pure simulator (lab4.maze.sim_robot,
fast, for batch runs and unit tests) and one over the simulator node's lockstep step and teleport
services (lab4.nodes.robot). Each drives one robot generation
(lab4.maze.robots: the RosBot unless told otherwise). The MyRobot names of the RosBot are kept
(`set_left_motors_velocity`, ...); the full FAIRIS-Lite / Webots face of both generations, for
controllers written for FAIRIS, is lab4.fairis, built on this interface.
"""
import abc
import functools
import math
import sys
from collections import namedtuple

import numpy as np

from lab4.common.pose2d import wrap
from lab4.maze.robots import ROBOTS, ROSBOT

TIMESTEP_MS = 32


def invalid_argument(call, **arguments):
    """Webots' answer to an argument that is not a finite number (NaN, inf, not a number at
    all): the error line naming the call and the argument, after which the caller ignores the
    call; None when every argument is a finite number."""
    for name, value in arguments.items():
        try:
            number = float(value)
        except (TypeError, ValueError):
            number = math.nan
        if not math.isfinite(number):
            return "Error: %s() called with an invalid '%s' argument (%r): ignored" % (call, name, value)
    return None


def report_invalid(line):
    """Print an invalid_argument line as Webots does: on stderr, and the run goes on."""
    print(line, file=sys.stderr, flush=True)


@functools.lru_cache(maxsize=None)
def lidar_ray_angles(n_rays):
    """Angle (rad, counter-clockwise from forward) of every ray of a FAIRIS range image of
    `n_rays`: that robot generation's layout (RobotModel.lidar_angles; the RosBot's 800 rays point
    3.14 - i * 6.28 / 799, so index 0 is backwards, 200 left, 400 forward, 600 right), else the
    RosBot's formula spread over n_rays. Computed once per n_rays, so read-only."""
    for model in ROBOTS.values():
        if model.lidar_rays == n_rays:
            return model.lidar_angles
    angles = 3.14 - np.arange(n_rays) * 6.28 / (n_rays - 1)
    angles.flags.writeable = False
    return angles


def lidar_rays_toward(bearing, half_width, n_rays):
    """Indices of the rays within `half_width` (rad) of `bearing` (rad, CCW from forward)."""
    return np.flatnonzero(np.abs(wrap(lidar_ray_angles(n_rays) - bearing)) <= half_width)


def lidar_median_range(ranges, bearing, half_width):
    """Median range (m) of the rays within `half_width` (rad) of `bearing` (rad, CCW from forward)
    that hit something; inf when none does."""
    ranges = np.asarray(ranges, dtype=float)
    rays = ranges[lidar_rays_toward(bearing, half_width, ranges.size)]
    rays = rays[np.isfinite(rays)]
    return float(np.median(rays)) if rays.size else math.inf


class RecognizedObject(namedtuple('RecognizedObject',
                                  'position size position_on_image size_on_image colors id',
                                  defaults=(0,))):
    """One landmark seen by camera recognition, with Webots' getter names.

    position: (x forward = depth to the cylinder axis, y left, z up) in m, relative to the camera;
    size: (width, height) in m; position_on_image: (u from the left, v from the top) in pixels;
    size_on_image: (w, h) in pixels; colors: (r, g, b) in 0..1; id: the landmark's number, 1.. in
    the world's order (Webots reports a node id, the same for the same object every step).
    """

    def getPosition(self):
        return list(self.position)

    def getSize(self):
        return list(self.size)

    def getPositionOnImage(self):
        return list(self.position_on_image)

    def getSizeOnImage(self):
        return list(self.size_on_image)

    def getColors(self):
        return list(self.colors)


class FairisRobot(abc.ABC):
    """FAIRIS-like calls over one robot of generation `model`; sensors read the state after the
    last completed `step`. Wheel commands are clamped to the model's maximum with a warning; a
    velocity or teleport pose that is not a finite number is an error line and the call is
    ignored (valid())."""

    timestep = TIMESTEP_MS
    model = ROSBOT

    @staticmethod
    def valid(call, **arguments):
        """True when every argument of `call` is a finite number; else its error line is
        printed (invalid_argument) and the caller ignores the call."""
        line = invalid_argument(call, **arguments)
        if line:
            report_invalid(line)
        return line is None

    @property
    def wheel_radius(self):
        return self.model.wheel_radius

    @property
    def axle_length(self):
        return self.model.axle_length

    @property
    def max_motor_velocity(self):
        return self.model.max_wheel_velocity

    def get_yaw(self):
        """The true heading (rad), as the camera orients what it recognises by it."""
        return self.get_pose()[2]

    def teleport_keeping(self, x, y, theta):
        """teleport_robot to (x, y, theta), a None keeping the robot's own."""
        pose = self.get_pose()
        self.teleport_robot(pose[0] if x is None else x, pose[1] if y is None else y, 0.0,
                            pose[2] if theta is None else theta)

    @abc.abstractmethod
    def set_left_motors_velocity(self, velocity):
        """Every left wheel, rad/s."""

    @abc.abstractmethod
    def set_right_motors_velocity(self, velocity):
        """Every right wheel, rad/s."""

    @abc.abstractmethod
    def set_wheel_velocity(self, wheel, velocity):
        """Wheel number `wheel` (model.wheel_names order) alone, rad/s. A side moves at the mean
        of its wheels' speeds; each encoder counts its own wheel."""

    def stop(self):
        self.set_left_motors_velocity(0.0)
        self.set_right_motors_velocity(0.0)

    def go_forward(self, velocity=1.0):
        """All wheels at `velocity` rad/s (clamped)."""
        self.set_left_motors_velocity(velocity)
        self.set_right_motors_velocity(velocity)

    @abc.abstractmethod
    def step(self, timestep=TIMESTEP_MS):
        """Advance the simulation by one 32 ms step; -1 once the simulation has ended, else 0."""

    @abc.abstractmethod
    def get_lidar_range_image(self):
        """model.lidar_rays ranges in FAIRIS order (m, inf = no hit); the RosBot's: index 0
        backwards, 200 left, 400 forward, 600 right."""

    @abc.abstractmethod
    def get_compass_reading(self):
        """Heading in whole degrees, 0 east, 90 north, counter-clockwise, in [0, 360)."""

    @abc.abstractmethod
    def get_heading(self):
        """The heading get_compass_reading rounds (degrees, with the same noise), for the
        Webots compass and inertial unit, which are not rounded."""

    @abc.abstractmethod
    def get_encoder_readings(self):
        """Cumulative wheel angles (rad), one per wheel in model.wheel_names order (the RosBot's:
        front-left, front-right, rear-left, rear-right)."""

    def get_front_left_motor_encoder_reading(self):
        return self.get_encoder_readings()[0]

    def get_front_right_motor_encoder_reading(self):
        return self.get_encoder_readings()[1]

    def get_rear_left_motor_encoder_reading(self):
        return self.get_encoder_readings()[2]

    def get_rear_right_motor_encoder_reading(self):
        return self.get_encoder_readings()[3]

    @abc.abstractmethod
    def get_distance_readings(self):
        """Infrared distance sensor readings (m), one per model.range_sensors entry."""

    @abc.abstractmethod
    def get_recognition_objects(self):
        """[RecognizedObject] the camera recognises now."""

    @abc.abstractmethod
    def get_gps(self):
        """(x, y, z) in m. For evaluation only: controllers must not localize or steer with it."""

    @abc.abstractmethod
    def get_pose(self):
        """The true pose (x, y, theta) of the robot centre, as a Webots supervisor reads it.
        For evaluation only, like the GPS."""

    @abc.abstractmethod
    def teleport_robot(self, x=0.0, y=0.0, z=0.0, theta=math.pi / 3):
        """FAIRIS's signature: the robot at (x, y) facing theta (rad); z is ignored (the arena is flat). The
        sensors read the new pose at once; encoders keep counting, as in Webots."""

    @abc.abstractmethod
    def get_time(self):
        """Simulation time in s."""

    @abc.abstractmethod
    def get_collision_count(self):
        """Number of wall or landmark contacts so far."""
