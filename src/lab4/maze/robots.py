"""The two robot generations FAIRIS-Lite has simulated, as the maze simulator models them.

One RobotModel per generation holds everything the simulation, the node and the robot interfaces
need to know about the robot: wheels, drive geometry, lidar layout, camera, GPS mount, footprint
and infrared distance sensors. The RosBot (FAIRIS-Lite Fall 2024 - Spring 2025) is the default
everywhere; the HamBot came after (FAIRIS_FACTS.md, "The two robot generations").
"""
import functools
import math
from collections import namedtuple

import numpy as np

RangeSensor = namedtuple('RangeSensor', 'name x y angle')
"""An infrared distance sensor: mounted (x forward, y left) m from the robot centre, pointing
`angle` rad counter-clockwise from forward."""

_FIELDS = (
    'name',                 # 'rosbot' | 'hambot': the --robot / robot:= value
    'label',                # the FAIRIS-Lite class name
    'wheel_names',          # one per wheel, in encoder order
    'wheel_sides',          # 'left' or 'right' per wheel: the sides of the differential drive
    'wheel_radius',         # m
    'axle_length',          # m, effective track, FAIRIS's axel_length
    'max_wheel_velocity',   # rad/s; commands beyond it are clamped with a warning
    'lidar_rays',           # rays of the range image, one layer over 360 degrees
    'lidar_first_angle',    # rad CCW from forward of ray 0 (backwards)
    'lidar_span',           # ray i points lidar_first_angle - i * lidar_span / lidar_divisions
    'lidar_divisions',
    'lidar_min_range',      # m; closer returns read +inf, as in Webots
    'lidar_max_range',      # m
    'lidar_resolution',     # m depth resolution; 0 = none
    'camera_width',         # pixels
    'camera_height',        # pixels
    'camera_fov',           # rad, horizontal
    'lens_offset',          # m ahead of the robot centre
    'lens_height',          # m above the floor (only moves objects up or down on the image)
    'lens_pitch',           # rad, up
    'gps_offset',           # m ahead of the robot centre
    'footprint_radius',     # m, the disc the collider moves among walls and landmarks
    'range_sensors',        # (RangeSensor, ...) infrared distance sensors
    'range_sensor_max',     # m; a distance sensor reads this when nothing is nearer
)


class RobotModel(namedtuple('RobotModel', _FIELDS)):
    """One robot generation (see the field comments in lab4.maze.robots)."""

    @property
    def lidar_angles(self):
        """Angle (rad, CCW from forward) of every ray of the range image, read-only."""
        return _lidar_angles(self)

    @property
    def lidar_step(self):
        """Angle (rad) from each ray of the range image to the next: a fan, clockwise."""
        return -self.lidar_span / self.lidar_divisions

    def side_mask(self):
        """(wheels,) bool: True for the left wheels."""
        return np.array([side == 'left' for side in self.wheel_sides])


@functools.lru_cache(maxsize=None)
def _lidar_angles(model):
    angles = model.lidar_first_angle - np.arange(model.lidar_rays) * model.lidar_span / model.lidar_divisions
    angles.flags.writeable = False
    return angles


# Husarion ROSbot as FAIRIS-Lite drives it. The lidar formula is FAIRIS's (3.14 - i * 6.28 / 799);
# the infrared sensors' mounts are the Webots ROSbot's as far as known (unverified): a pair at the
# front corners angled 0.13 rad outwards, a pair at the rear, 2 m range.
ROSBOT = RobotModel(
    name='rosbot', label='RosBot',
    wheel_names=('front_left_wheel', 'front_right_wheel', 'rear_left_wheel', 'rear_right_wheel'),
    wheel_sides=('left', 'right', 'left', 'right'),
    wheel_radius=0.043, axle_length=0.265, max_wheel_velocity=26.0,
    lidar_rays=800, lidar_first_angle=3.14, lidar_span=6.28, lidar_divisions=799,
    lidar_min_range=0.09, lidar_max_range=12.0, lidar_resolution=0.01,
    camera_width=640, camera_height=480, camera_fov=1.04,
    lens_offset=0.107, lens_height=0.2, lens_pitch=math.radians(4.0),
    gps_offset=0.02, footprint_radius=0.12,
    range_sensors=(RangeSensor('front_left', 0.1, 0.05, 0.13), RangeSensor('front_right', 0.1, -0.05, -0.13),
                   RangeSensor('rear_left', -0.1, 0.05, math.pi - 0.13),
                   RangeSensor('rear_right', -0.1, -0.05, 0.13 - math.pi)),
    range_sensor_max=2.0)

# HamBot (FAIRIS-Lite Fall 2025 on): two wheels on casters, a 360-ray lidar one degree apart (ray 0
# backwards, 90 left, 180 forward, 270 right), the camera 0.079 m ahead of the centre, level, and the
# GPS at the centre (HamBot.proto). Fall 2025's robot had an 18 rad/s motor, a 0.07-3 m lidar and a
# 640 x 480 image; these are the later figures. Footprint: a disc around the 0.15 x 0.14 m body and
# the wheels 0.09 m either side.
HAMBOT = RobotModel(
    name='hambot', label='HamBot',
    wheel_names=('left_wheel', 'right_wheel'), wheel_sides=('left', 'right'),
    wheel_radius=0.045, axle_length=0.184, max_wheel_velocity=20.0,
    lidar_rays=360, lidar_first_angle=math.pi, lidar_span=2.0 * math.pi, lidar_divisions=360,
    lidar_min_range=0.05, lidar_max_range=12.0, lidar_resolution=0.0,
    camera_width=224, camera_height=224, camera_fov=0.785,
    lens_offset=0.079, lens_height=0.1, lens_pitch=0.0,
    gps_offset=0.0, footprint_radius=0.11,
    range_sensors=(), range_sensor_max=0.0)

ROBOTS = {m.name: m for m in (ROSBOT, HAMBOT)}


def robot_model(name):
    """The RobotModel called `name`; ValueError (one line) for any other name."""
    try:
        return ROBOTS[str(name)]
    except KeyError:
        raise ValueError('unknown robot %r (robots: %s)' % (name, ', '.join(sorted(ROBOTS))))
