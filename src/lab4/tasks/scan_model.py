"""The lidar range image as a measurement of the cell: what the robot sees of the walls, against the map.

For every cell the map gives the range the lidar would read from the cell centre at each of a fixed
set of world angles (walls as the simulator's boxes, landmark cylinders as circles; computed once
per world). A scan taken at (about) a centre is turned into the same form: each ray's end point,
moved by the robot's known offset from the centre (a drive passes a centre a few cm late), gives a
range at a world angle from the centre, and the ray nearest each of the fixed angles stands for it.
Each angle then scores the cell by the beam model of Thrun et al. (Probabilistic Robotics 6.3): a
Gaussian on the range residual mixed with a uniform share for rays that graze a wall end or hit
something unmodelled,

    p(r | cell) = (1 - outlier) N(r - expected; 0, sigma) + outlier / max_range,

multiplied over the angles. The four compass directions are among the angles, so this contains the
cell's wall configuration (W N E S within one cell); the other angles tell apart cells whose walls
alike but whose corridors run on differently. The angles are a few degrees apart so that neighbouring
rays, which share the same error when the robot stands a little off the centre, are not counted
many times.

Where the robot stands in its cell follows from the same comparison (`offset`): a wall face east
of the centre that reads 5 cm short puts the robot 5 cm east of it.
"""
import math

import numpy as np

from lab4.maze.ray_casting import cast_rays, landmark_circles, wall_edges
from lab4.maze.robot_api import lidar_median_range

DEFAULT_ANGLES = 72         # one every 5 degrees (E, N, W and S among them)
DEFAULT_SIGMA = 0.15        # m
DEFAULT_OUTLIER = 0.05
MAX_RANGE = 12.0            # m, the lidar's (both generations); no return reads as this
AXIS_ANGLES = np.radians([0.0, 90.0, 180.0, 270.0])     # E, N, W, S
AXIS_SIGNS = ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))
OFFSET_HALF_WIDTH = math.radians(5.0)   # rays either side of an axis whose median reads it
OFFSET_TOLERANCE = 0.4      # share of a cell; a reading further from the map's is another surface


class ScanModel(object):
    """P(range image | cell) for every cell of `world` (a grid world)."""

    def __init__(self, world, n_angles=DEFAULT_ANGLES, sigma=DEFAULT_SIGMA, outlier=DEFAULT_OUTLIER,
                 max_range=MAX_RANGE):
        self.tolerance = OFFSET_TOLERANCE * world.cell_size
        if not (n_angles >= 4 and sigma > 0.0 and 0.0 < outlier < 1.0 and max_range > 0.0):
            raise ValueError('scan model needs n_angles >= 4, sigma > 0, 0 < outlier < 1 and '
                             'max_range > 0, got %r, %r, %r, %r' % (n_angles, sigma, outlier, max_range))
        self.sigma, self.outlier, self.max_range = float(sigma), float(outlier), float(max_range)
        self.angles = np.arange(n_angles) * (2.0 * math.pi / n_angles)
        edges, circles = wall_edges(world.walls), landmark_circles(world.landmarks)
        # The model angles' ranges, then those east, north, west and south (for `offset`), of every
        # centre: one cast per centre.
        rays = np.concatenate([self.angles, AXIS_ANGLES])
        ranges = np.array([cast_rays(x, y, rays, edges, circles) for x, y in world.cell_centers()]).reshape(-1, rays.size)
        self.expected = np.minimum(ranges[:, :n_angles], self.max_range)
        self.axes = ranges[:, n_angles:]

    def ranges_from_centre(self, ranges, ray_angles, heading, offset=(0.0, 0.0)):
        """(n_angles,) range at each model angle from the cell centre, from a scan whose rays
        point `ray_angles` (rad, CCW from forward) off `heading` (rad, CCW from east), taken with
        the robot `offset` (x, y) m from the centre. No return counts as max_range."""
        ranges = np.minimum(np.where(np.isfinite(ranges), ranges, self.max_range), self.max_range)
        world = heading + np.asarray(ray_angles, dtype=float)
        x = offset[0] + ranges * np.cos(world)
        y = offset[1] + ranges * np.sin(world)
        angle = np.mod(np.arctan2(y, x), 2.0 * math.pi)
        order = np.argsort(angle)
        angle, rho = angle[order], np.hypot(x, y)[order]
        # The ray nearest each model angle, across the 0 / 2 pi seam.
        ring = np.concatenate([angle - 2.0 * math.pi, angle, angle + 2.0 * math.pi])
        index = np.clip(np.searchsorted(ring, self.angles), 1, ring.size - 1)
        nearer = np.where(self.angles - ring[index - 1] < ring[index] - self.angles, index - 1, index)
        return np.minimum(rho[nearer % angle.size], self.max_range)

    def log_likelihood(self, measured):
        """(n_cells,) log P(scan | cell) of ranges_from_centre's output."""
        z = (measured[np.newaxis, :] - self.expected) / self.sigma
        gauss = np.exp(-0.5 * z * z) / (self.sigma * math.sqrt(2.0 * math.pi))
        return np.log((1.0 - self.outlier) * gauss + self.outlier / self.max_range).sum(axis=1)

    def offset(self, ranges, heading, cell):
        """(dx, dy) m of the robot from the centre of 1-based `cell` by the lidar's ranges east,
        north, west and south (median of the rays within OFFSET_HALF_WIDTH, `heading` rad CCW
        from east) against the map's from the centre: each wall face that reads within
        OFFSET_TOLERANCE of the map moves the estimate along its axis; 0 on an axis without one."""
        shift = [[], []]
        for angle, expected, sign in zip(AXIS_ANGLES, self.axes[cell - 1], AXIS_SIGNS):
            read = lidar_median_range(ranges, angle - heading, OFFSET_HALF_WIDTH)
            if math.isfinite(read) and math.isfinite(expected) and abs(expected - read) < self.tolerance:
                axis = 0 if sign[0] else 1
                shift[axis].append((expected - read) * (sign[0] + sign[1]))
        return tuple(float(np.mean(s)) if s else 0.0 for s in shift)

    def residuals(self, measured, cell):
        """(n_angles,) measured minus expected range at 1-based `cell` (for calibration)."""
        return measured - self.expected[cell - 1]
