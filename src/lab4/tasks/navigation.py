"""Cell-to-cell motion of a FairisRobot from its wheel encoders and compass (never the GPS).

The heading is the encoder odometry anchored to the compass (`HeadingTracker`): the encoders give
smooth sub-degree relative rotation, the compass (whole degrees, maybe noisy) removes their drift.
Turns and drives run at full wheel speed and brake on a deceleration ramp, the last step sized so
the motion ends on its target. A drive holds its compass heading and, with `lidar=True` (Task 2's
navigator) and a wall ahead, ends where the forward lidar says the cell centre is: that resets
encoder slip every move, so position errors cannot build up along a run. With `lidar=False`
(Task 1: encoders and compass only) a drive ends on the encoder distance.

API used by both maze controllers:
    nav = CellNavigator(robot, cell_size, lidar=True)
    nav.turn_to('N')                      # or a compass heading in degrees
    nav.rotate(360, on_step=f)            # relative, f(nav) -> True stops early
    nav.move('E', cells=1, on_cell=g)     # turn, drive; g(k) at each centre passed, the last one stopped
"""
import math
from collections import namedtuple

import numpy as np

from lab4.maze.drive import body_velocity, wheel_velocities
from lab4.maze.robot_api import lidar_median_range, lidar_ray_angles
from lab4.maze.world import DEFAULT_WALL_WIDTH

# Compass heading (degrees, 0 east, counter-clockwise) of each grid direction.
HEADINGS = {'E': 0.0, 'N': 90.0, 'W': 180.0, 'S': 270.0}
# clear_ahead: the strip is the footprint radius + STRIP_MARGIN either side of the drive; this many
# returns in it are an obstacle (fewer are lidar noise: a wall end 0.5 m away gives tens).
STRIP_MARGIN = 0.03
STRIP_RETURNS = 3


class SimulationEnded(Exception):
    """robot.step() returned -1: the simulation is over, the controller must stop."""


class BlockedMove(Exception):
    """The forward lidar sees something closer than the drive's end plus clearance: not started."""


MotionParams = namedtuple('MotionParams', (
    'max_wheel',        # rad/s, wheel speed cap; None: the robot's maximum (FAIRIS clamps there)
    'linear_decel',     # m/s^2 of the braking ramp at the end of a drive
    'angular_decel',    # rad/s^2 of the braking ramp at the end of a turn
    'heading_gain',     # 1/s, turn rate per radian of heading error while driving
    'turn_tolerance',   # deg, a turn is done within this
    'compass_gain',     # 0..1, weight of each compass reading against the encoder odometry
    'snap_window',      # m, the forward lidar may set the remaining distance within this of the end
    'snap_tolerance',   # m, ... when it agrees with the encoders this well
    'front_half_width', # deg, rays either side of the travel direction for the forward range
    'clearance',        # m, free range a drive needs beyond its end: the robot's footprint radius + this
))
DEFAULT_MOTION = MotionParams(max_wheel=None, linear_decel=4.0, angular_decel=60.0,
                              heading_gain=8.0, turn_tolerance=0.25, compass_gain=0.25,
                              snap_window=0.6, snap_tolerance=0.2, front_half_width=2.0,
                              clearance=0.13)


def angle_diff(a, b):
    """a - b in degrees, wrapped to [-180, 180)."""
    return (a - b + 180.0) % 360.0 - 180.0


def direction_heading(direction):
    """Compass heading of 'N'/'E'/'S'/'W', or a heading in degrees passed through."""
    if isinstance(direction, str):
        try:
            return HEADINGS[direction]
        except KeyError:
            raise ValueError('unknown direction %r (expected one of N, E, S, W)' % direction)
    return float(direction) % 360.0


def nearest_direction(heading):
    """'N'/'E'/'S'/'W' closest to a compass heading."""
    return min(HEADINGS, key=lambda d: abs(angle_diff(heading, HEADINGS[d])))


class HeadingTracker(object):
    """Heading and distance travelled from the encoders, the heading anchored to the compass.

    The robot's generation (robot.model) says which encoders are on which side; a side moves at the
    mean of its wheels, and the wheel radius and axle length are the robot's.

    Each step the heading moves by the encoders' rotation and then a `gain` share of the way to the
    compass reading. Compass rounding averages out while turning; a compass reading error of sigma
    leaves about sigma * sqrt(gain / (2 - gain)) in the estimate.
    """

    def __init__(self, robot, gain=DEFAULT_MOTION.compass_gain):
        self.robot, self.gain = robot, gain
        self._radius, self._axle = robot.wheel_radius, robot.axle_length
        left = robot.model.side_mask()
        self._left, self._right = np.flatnonzero(left).tolist(), np.flatnonzero(~left).tolist()
        self._last = robot.get_encoder_readings()
        self.heading = float(robot.get_compass_reading())
        self.distance = 0.0     # m, forward travel of the robot centre since construction

    def update(self):
        enc = self.robot.get_encoder_readings()
        forward, turn = body_velocity(self._side_turn(enc, self._left), self._side_turn(enc, self._right),
                                      self._radius, self._axle)
        self._last = enc
        self.distance += forward
        predicted = self.heading + math.degrees(turn)
        error = angle_diff(float(self.robot.get_compass_reading()), predicted)
        self.heading = (predicted + self.gain * error) % 360.0

    def _side_turn(self, enc, wheels):
        """Mean angle (rad) the wheels of one side turned since the last update."""
        turn = 0.0
        for i in wheels:
            turn += enc[i] - self._last[i]
        return turn / len(wheels)


class CellNavigator(object):
    """Turns and cell moves over a FairisRobot; every call returns with the robot stopped."""

    def __init__(self, robot, cell_size=1.0, params=DEFAULT_MOTION, wall_width=DEFAULT_WALL_WIDTH,
                 lidar=True):
        self.robot, self.cell_size, self.params = robot, float(cell_size), params
        self.lidar = lidar
        self.dt = robot.timestep / 1000.0
        # The drive geometry and limits of the robot's generation.
        self.max_wheel = robot.max_motor_velocity if params.max_wheel is None else params.max_wheel
        self.clearance = robot.model.footprint_radius + params.clearance
        self.max_speed = self.max_wheel * robot.wheel_radius                            # m/s
        self.max_rate = 2.0 * self.max_wheel * robot.wheel_radius / robot.axle_length   # rad/s, in place
        self.tracker = HeadingTracker(robot, params.compass_gain)
        # Distance from a cell centre to the face of a wall on that cell's edge.
        self.wall_face = 0.5 * self.cell_size - 0.5 * wall_width
        # Farthest forward range a drive's end is set by. Down a corridor longer than the lidar's
        # range, the forward rays (a heading error beyond their half width) graze its side walls
        # at wall_face / sin(angle): beyond this (twice the half width) that is what they read.
        self.snap_range = self.wall_face / math.sin(math.radians(2.0 * params.front_half_width))
        self.target_heading = direction_heading(nearest_direction(self.tracker.heading))
        self.travelled = 0.0    # m along the current (or last) drive

    @property
    def heading(self):
        return self.tracker.heading

    @property
    def facing(self):
        return nearest_direction(self.tracker.heading)

    # -- primitives ------------------------------------------------------------------------
    def step(self, left, right):
        """Command wheel speeds (rad/s, scaled to the cap keeping their ratio) for one step."""
        cap = self.max_wheel
        scale = max(1.0, abs(left) / cap, abs(right) / cap)
        # Clip as well: the division can leave the cap + 1e-9, which the robot clamps with a warning.
        self.robot.set_left_motors_velocity(max(-cap, min(cap, left / scale)))
        self.robot.set_right_motors_velocity(max(-cap, min(cap, right / scale)))
        if self.robot.step(self.robot.timestep) == -1:
            raise SimulationEnded()
        self.tracker.update()

    def stop(self):
        self.robot.stop()

    def _wheels(self, linear, angular):
        """(left, right) wheel speeds (rad/s) of the robot for a body velocity."""
        return wheel_velocities(linear, angular, self.robot.wheel_radius, self.robot.axle_length)

    def _turn_rate(self, remaining_rad):
        """Signed turn rate (rad/s) for `remaining_rad` still to go: cap, ramp, land on it."""
        rate = min(self.max_rate, math.sqrt(2.0 * self.params.angular_decel * abs(remaining_rad)),
                   abs(remaining_rad) / self.dt)
        return math.copysign(rate, remaining_rad)

    def rotate(self, degrees, on_step=None):
        """Turn in place by `degrees` (CCW positive, may exceed 360); on_step(self) after every step,
        a true return stops the rotation there. Returns the degrees actually turned."""
        turned = 0.0
        while abs(degrees - turned) > self.params.turn_tolerance:
            remaining = math.radians(degrees - turned)
            rate = self._turn_rate(remaining)
            before = self.tracker.heading
            self.step(*self._wheels(0.0, rate))
            turned += angle_diff(self.tracker.heading, before)
            if on_step is not None and on_step(self):
                break
            if abs(rate) * self.dt >= abs(remaining) - 1e-9:
                break   # the landing step: what is left is compass noise, not rotation
        self.stop()
        self.target_heading = direction_heading(nearest_direction(self.tracker.heading))
        return turned

    def turn_to(self, direction):
        """Turn the shorter way to a direction ('N', 'E', 'S', 'W') or compass heading (deg)."""
        target = direction_heading(direction)
        self.rotate(angle_diff(target, self.tracker.heading))
        self.target_heading = target

    def drive(self, distance, on_cell=None, first=None, brake=True):
        """Drive `distance` m forward holding the target heading; on_cell(k) each time the robot
        passes a cell centre before the end, the k-th (k = 1, 2, ...) `first` m (default one
        cell) + k - 1 cells from where it began, with `travelled` (m since then) set; a true
        return ends the drive at the next centre instead, braking. Stops at the end; without
        `brake` it arrives at full speed and leaves the wheels running (an arc follows). With
        the lidar, raises BlockedMove, without moving, when the forward lidar sees an obstacle
        in the way (the controller's idea of where it is must be wrong)."""
        ahead = self.front_range() if self.lidar else math.inf
        if ahead < distance + self.clearance:
            raise BlockedMove('obstacle %.2f m ahead, drive needs %.2f m'
                              % (ahead, distance + self.clearance))
        first = self.cell_size if first is None else float(first)
        start = self.tracker.distance
        target, fixes, passed = distance, [], 0
        while True:
            self.travelled = travelled = self.tracker.distance - start
            if self.lidar and target - travelled <= self.params.snap_window:
                fix = self._lidar_remaining(target - travelled)
                if fix is not None:
                    fixes.append(travelled + fix)
                    target = float(np.mean(fixes))
            remaining = target - travelled
            if remaining <= 1e-4:
                break
            speed = min(self.max_speed, remaining / self.dt,
                        math.sqrt(2.0 * self.params.linear_decel * remaining) if brake else math.inf)
            self.step(*self._wheels(speed, self.params.heading_gain * self._heading_error()))
            self.travelled = travelled = self.tracker.distance - start
            while on_cell is not None and first + passed * self.cell_size <= travelled + 1e-6 \
                    and first + passed * self.cell_size < distance - 0.25 * self.cell_size:
                passed += 1
                if on_cell(passed):
                    distance = target = first + passed * self.cell_size
                    fixes, brake = [], True
        if brake:
            self.stop()

    def arc(self, degrees, radius, on_step=None):
        """Drive forward along a circle of `radius` m, turning `degrees` (CCW positive), as fast
        as the wheel cap allows on it (the outer wheel at the cap); on_step(self, turned) after
        every step, a true return brakes to a stop on the circle there. Ends at that speed, the
        wheels running (a drive follows), unless it braked. Returns the degrees turned."""
        rate = self.max_speed / (radius + 0.5 * self.robot.axle_length)        # rad/s
        sign, turned, braking = math.copysign(1.0, degrees), 0.0, False
        while sign * (degrees - turned) > self.params.turn_tolerance:
            remaining = math.radians(sign * (degrees - turned))
            if braking:
                rate -= self.params.linear_decel / radius * self.dt
                if rate <= 0.0:
                    break
            step_rate = min(rate, remaining / self.dt)
            before = self.tracker.heading
            self.step(*self._wheels(step_rate * radius, sign * step_rate))
            turned += angle_diff(self.tracker.heading, before)
            if not braking and on_step is not None and on_step(self, turned):
                braking = True
        if braking:
            self.stop()
        self.target_heading = direction_heading(nearest_direction(self.tracker.heading))
        return turned

    def move(self, direction, cells=1, on_cell=None):
        """Turn to `direction` and drive `cells` cells; on_cell(k) as the robot passes the centres
        of the cells before the last (without stopping)."""
        self.turn_to(direction)
        self.drive(cells * self.cell_size, on_cell)

    # -- lidar ------------------------------------------------------------------------------
    def front_range(self):
        """Median lidar range along the target heading (m, inf when nothing is hit)."""
        return lidar_median_range(self.robot.get_lidar_range_image(), self._heading_error(),
                                  math.radians(self.params.front_half_width))

    def clear_ahead(self, direction, length, ranges=None):
        """True when the strip the robot's footprint (plus a margin) sweeps on a straight drive of
        `length` m towards `direction` (as turn_to takes it) from where it stands holds fewer than
        STRIP_RETURNS lidar returns of `ranges` (default: a fresh range image). Unlike the
        forward median this sees a wall end that reaches into the drive beside its centre line."""
        ranges = np.asarray(self.robot.get_lidar_range_image() if ranges is None else ranges, dtype=float)
        bearing = math.radians(angle_diff(direction_heading(direction), self.tracker.heading))
        angles = lidar_ray_angles(ranges.size) - bearing
        hit = np.isfinite(ranges)
        along, across = ranges[hit] * np.cos(angles[hit]), ranges[hit] * np.sin(angles[hit])
        half = self.robot.model.footprint_radius + STRIP_MARGIN
        inside = (along > 0.0) & (along < length + half) & (np.abs(across) < half)
        return int(inside.sum()) < STRIP_RETURNS

    def _heading_error(self):
        """Target heading minus the current one (rad, wrapped): the target's bearing from forward."""
        return math.radians(angle_diff(self.target_heading, self.tracker.heading))

    def _lidar_remaining(self, remaining):
        """Distance to the target centre by the forward lidar, or None. A wall face ahead sits
        wall_face + k cells beyond a cell centre; k is the one that agrees with the encoders, and
        only within snap_tolerance of them (a cylinder or a wall end ahead fails that), and only
        up to snap_range ahead (inf, no return, is beyond it)."""
        front = self.front_range()
        if front > self.snap_range:
            return None
        ahead = front - self.wall_face
        lidar = ahead - round((ahead - remaining) / self.cell_size) * self.cell_size
        return lidar if abs(lidar - remaining) <= self.params.snap_tolerance else None
