"""The kinematic FAIRIS maze simulation: one robot in one world, advanced in 32 ms steps.

Per step the commanded wheel speeds (clamped at 26 rad/s) drive the robot along an exact arc; the
collider cuts any translation that would overlap a wall or landmark. Encoders count the wheels'
commanded rotation (with slip the ground moves less or more than the encoders say). Sensors are
read after a step: each is computed lazily, once per step, only when read.

Noise is drawn from a numpy Generator seeded by (seed, step number, sensor), so a run's noise does
not depend on which sensors a controller happens to read: the in-process robot and the ROS node,
which publishes every sensor every step, see the same series for the same seed and commands.
"""
import math

import numpy as np

from lab4.maze.camera import Camera
from lab4.maze.collision import Collider
from lab4.maze.drive import body_velocity, clamp_wheel_velocity, integrate_arc
from lab4.maze.ray_casting import cast_rays, frame_edges
from lab4.maze.robot_api import MAX_MOTOR_VELOCITY, TIMESTEP_MS, lidar_ray_angles
from lab4.maze.world import StartPose

STEP_SECONDS = TIMESTEP_MS / 1000.0
LIDAR_MIN_RANGE = 0.09          # m; closer returns read +inf, as in Webots
LIDAR_MAX_RANGE = 12.0          # m
LIDAR_RESOLUTION = 0.01         # m, depth resolution
GPS_OFFSET = 0.02               # m ahead of the robot centre
GPS_HEIGHT = 0.0                # m, z reported by the GPS (unverified)

# Ray i of the range image points LIDAR_ANGLES[i] from forward, counter-clockwise positive:
# index 0 backwards, 200 left, 400 forward, 600 right (FAIRIS's clockwise order).
LIDAR_ANGLES = lidar_ray_angles()

# lidar_sigma: m, Gaussian on every range; encoder_slip: relative Gaussian on each side's ground
# speed per step; compass_sigma: degrees, Gaussian before rounding. 'default' is FAIRIS's noise-free
# world; 'noisy' uses the lidar sigma of FAIRIS's noisy world variant plus modest slip and compass
# noise, to show how controllers cope.
NOISE_PROFILES = {
    'default': {'lidar_sigma': 0.0, 'encoder_slip': 0.0, 'compass_sigma': 0.0},
    'noisy': {'lidar_sigma': 0.1, 'encoder_slip': 0.02, 'compass_sigma': 1.0},
}
_LIDAR, _SLIP, _COMPASS = 0, 1, 2      # noise stream ids


def noise_parameters(noise):
    """A full noise dict from a profile name or a dict of overrides of the 'default' profile."""
    if isinstance(noise, str):
        if noise not in NOISE_PROFILES:
            raise ValueError('unknown noise profile %r (profiles: %s)'
                             % (noise, ', '.join(sorted(NOISE_PROFILES))))
        return dict(NOISE_PROFILES[noise])
    params = dict(NOISE_PROFILES['default'])
    unknown = set(noise or {}) - set(params)
    if unknown:
        raise ValueError('unknown noise parameter(s): %s' % ', '.join(sorted(unknown)))
    params.update({k: float(v) for k, v in (noise or {}).items()})
    return params


class MazeSimulation(object):
    """World + robot state + sensors. `step()` advances 32 ms; False once the simulation ended."""

    def __init__(self, world, start_pose=None, seed=0, noise='default', max_time=None, camera=None):
        self.world = world
        self.seed = int(seed)
        self.noise = noise_parameters(noise)
        self.max_time = max_time
        self.camera = camera or Camera()
        self.collider = Collider(world)
        self.edges = frame_edges(self.collider.frames)
        self.steps = 0
        self.ended = False
        self.left = self.right = 0.0
        self.encoders = np.zeros(4)
        self._cache = {}
        pose = start_pose if start_pose is not None else world.start(0)
        self.teleport(*StartPose(*pose))

    @property
    def time(self):
        return self.steps * STEP_SECONDS

    @property
    def pose(self):
        return StartPose(self.x, self.y, self.theta)

    @property
    def collisions(self):
        return self.collider.count

    def teleport(self, x, y, theta):
        """Put the robot at a pose (FAIRIS teleport); encoders keep counting, as in Webots."""
        self.x, self.y = float(x), float(y)
        self.theta = math.atan2(math.sin(theta), math.cos(theta))
        self._cache = {}

    def set_wheel_velocities(self, left=None, right=None):
        """Command the wheel speeds (rad/s; None keeps a side); returns the sides that were clamped."""
        clamped = []
        if left is not None:
            self.left, hit = clamp_wheel_velocity(left, MAX_MOTOR_VELOCITY)
            clamped += ['left'] if hit else []
        if right is not None:
            self.right, hit = clamp_wheel_velocity(right, MAX_MOTOR_VELOCITY)
            clamped += ['right'] if hit else []
        return clamped

    def end(self):
        self.ended = True

    def step(self):
        if self.ended or (self.max_time is not None and self.time >= self.max_time - 1e-9):
            self.ended = True
            return False
        left, right = self.left, self.right
        slip = self.noise['encoder_slip']
        if slip > 0.0:
            factor = 1.0 + slip * self._rng(_SLIP).standard_normal(2)
            left, right = left * factor[0], right * factor[1]
        linear, angular = body_velocity(left, right)
        nx, ny, ntheta = integrate_arc(self.x, self.y, self.theta, linear, angular, STEP_SECONDS)
        self.x, self.y, _ = self.collider.move(self.x, self.y, nx, ny)
        self.theta = math.atan2(math.sin(ntheta), math.cos(ntheta))
        self.encoders += STEP_SECONDS * np.array([self.left, self.right, self.left, self.right])
        self.steps += 1
        self._cache = {}
        return True

    def _rng(self, stream):
        return np.random.default_rng((self.seed, self.steps, stream))

    def _once(self, sensor, read):
        """read()'s value for this step: computed at the step's first read of `sensor`, then kept."""
        if sensor not in self._cache:
            self._cache[sensor] = read()
        return self._cache[sensor]

    def lidar(self):
        """800 ranges in FAIRIS order (m; +inf for no return), computed once per step."""
        return self._once('lidar', self._lidar)

    def _lidar(self):
        ranges = cast_rays(self.x, self.y, self.theta + LIDAR_ANGLES, self.edges, self.collider.circles)
        sigma = self.noise['lidar_sigma']
        if sigma > 0.0:
            ranges = ranges + sigma * self._rng(_LIDAR).standard_normal(ranges.shape)
        ranges = np.round(ranges / LIDAR_RESOLUTION) * LIDAR_RESOLUTION
        ranges[(ranges < LIDAR_MIN_RANGE) | (ranges > LIDAR_MAX_RANGE)] = np.inf
        return ranges

    def compass(self):
        """Heading in whole degrees, FAIRIS convention: 0 east, 90 north, CCW, in [0, 360)."""
        return self._once('compass', self._compass)

    def _compass(self):
        degrees = math.degrees(self.theta)
        sigma = self.noise['compass_sigma']
        if sigma > 0.0:
            degrees += sigma * self._rng(_COMPASS).standard_normal()
        return int(round(degrees)) % 360

    def gps(self):
        return self._once('gps', lambda: (self.x + GPS_OFFSET * math.cos(self.theta),
                                          self.y + GPS_OFFSET * math.sin(self.theta), GPS_HEIGHT))

    def recognitions(self):
        """[RecognizedObject] the camera recognises now, computed once per step."""
        return self._once('camera', lambda: self.camera.recognise(self.x, self.y, self.theta,
                                                                  self.world.landmarks, self.edges))
