"""The FAIRIS-like robot interface every maze controller is written against.

Two implementations stand behind it: an in-process one over the pure simulator (fast, for batch runs
and unit tests) and one over the simulator node's ROS topics. A FAIRIS controller keeps its calls:
the MyRobot names below, `robot.experiment_supervisor.step(robot.timestep)` and `.getTime()`, and
the Webots device handles `robot.rgb_camera`, `robot.lidar`, `robot.compass`.
"""
import abc
import functools
import math
from collections import namedtuple

import numpy as np

from lab4.common.pose2d import wrap

TIMESTEP_MS = 32
WHEEL_RADIUS = 0.043          # m
AXLE_LENGTH = 0.265           # m, effective track as FAIRIS uses it
MAX_MOTOR_VELOCITY = 26.0     # rad/s, FAIRIS clamps (and warns) beyond this
LIDAR_RAYS = 800


@functools.lru_cache(maxsize=None)
def lidar_ray_angles(n_rays=LIDAR_RAYS):
    """Angle (rad, counter-clockwise from forward) of every ray of the FAIRIS range image: ray i
    points 3.14 - i * 6.28 / (n - 1), so index 0 is backwards, 200 left, 400 forward, 600 right.
    Computed once per n_rays (every lidar_rays_toward call needs it), so read-only."""
    angles = 3.14 - np.arange(n_rays) * 6.28 / (n_rays - 1)
    angles.flags.writeable = False
    return angles


def lidar_rays_toward(bearing, half_width, n_rays=LIDAR_RAYS):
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
                                  'position size position_on_image size_on_image colors')):
    """One landmark seen by camera recognition, with Webots' getter names.

    position: (x forward = depth to the cylinder axis, y left, z up) in m, relative to the camera;
    size: (width, height) in m; position_on_image: (u from the left, v from the top) in pixels;
    size_on_image: (w, h) in pixels; colors: (r, g, b) in 0..1.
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


class WebotsDevice(object):
    """A Webots device handle whose getters forward to the robot."""

    def __init__(self, **getters):
        self.__dict__.update(getters)


class FairisRobot(abc.ABC):
    """FAIRIS-like calls; sensors read the state after the last completed `step`."""

    timestep = TIMESTEP_MS
    wheel_radius = WHEEL_RADIUS
    axle_length = AXLE_LENGTH
    max_motor_velocity = MAX_MOTOR_VELOCITY

    @property
    def experiment_supervisor(self):
        """FAIRIS controllers step and read the time through the Webots supervisor."""
        return WebotsDevice(step=self.step, getTime=self.get_time)

    @property
    def rgb_camera(self):
        return WebotsDevice(getRecognitionObjects=self.get_recognition_objects,
                            getRecognitionNumberOfObjects=lambda: len(self.get_recognition_objects()))

    @property
    def lidar(self):
        return WebotsDevice(getRangeImage=lambda: list(self.get_lidar_range_image()))

    @property
    def compass(self):
        # Webots' compass points north in the robot frame; FAIRIS turns it into the heading.
        heading = math.radians(self.get_compass_reading())
        return WebotsDevice(getValues=lambda: [math.sin(heading), math.cos(heading), 0.0])

    @abc.abstractmethod
    def set_left_motors_velocity(self, velocity):
        """Both left wheels, rad/s (clamped to +-26 with a warning)."""

    @abc.abstractmethod
    def set_right_motors_velocity(self, velocity):
        """Both right wheels, rad/s (clamped to +-26 with a warning)."""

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
        """800 ranges in FAIRIS order: index 0 backwards, 200 left, 400 forward, 600 right (m, inf = no hit)."""

    @abc.abstractmethod
    def get_compass_reading(self):
        """Heading in whole degrees, 0 east, 90 north, counter-clockwise, in [0, 360)."""

    @abc.abstractmethod
    def get_encoder_readings(self):
        """Cumulative wheel angles (rad): front-left, front-right, rear-left, rear-right."""

    def get_front_left_motor_encoder_reading(self):
        return self.get_encoder_readings()[0]

    def get_front_right_motor_encoder_reading(self):
        return self.get_encoder_readings()[1]

    def get_rear_left_motor_encoder_reading(self):
        return self.get_encoder_readings()[2]

    def get_rear_right_motor_encoder_reading(self):
        return self.get_encoder_readings()[3]

    @abc.abstractmethod
    def get_recognition_objects(self):
        """[RecognizedObject] the camera recognises now."""

    @abc.abstractmethod
    def get_gps(self):
        """(x, y, z) in m. For evaluation only: controllers must not localize or steer with it."""

    @abc.abstractmethod
    def get_time(self):
        """Simulation time in s."""

    @abc.abstractmethod
    def get_collision_count(self):
        """Number of wall or landmark contacts so far."""
