"""Walls west, north, east and south of a cell centre, read from one lidar scan and the compass.

The directions are the compass's, not the robot's: the rays that point each way are found from the
heading, so the robot may face anywhere (even diagonally) when it reads. A few rays around each
direction are combined by their median, which keeps one noisy or grazing ray from deciding.
"""
import math
from collections import namedtuple

import numpy as np

from lab4.maze.robot_api import lidar_rays_toward
from lab4.maze.world import DIRECTIONS
from lab4.tasks.navigation import HEADINGS

# Rays within this angle of a direction are used: at +-4 degrees a wall 0.49 m away reads 0.49 m
# within 1.2 mm, and the rays stay inside a 1 m corridor for well over a cell.
DEFAULT_HALF_WIDTH_DEG = 4.0

WallObservation = namedtuple('WallObservation', 'walls distances')
"""walls: (4,) bool in W N E S order; distances: (4,) median range per direction (m, inf = no hit)."""


def direction_rays(compass_deg, n_rays, half_width_deg=DEFAULT_HALF_WIDTH_DEG):
    """{direction: ray indices} of the rays within `half_width_deg` of W, N, E and S in a range
    image of `n_rays` (the ray count names the robot generation's layout)."""
    return {d: lidar_rays_toward(math.radians(HEADINGS[d] - compass_deg), math.radians(half_width_deg), n_rays)
            for d in DIRECTIONS}


def wall_threshold(cell_size):
    """Range below which a direction counts as walled.

    From a cell centre the near wall face is half a cell away (0.49 m in 1 m cells) and the next
    possible face one and a half cells away; halfway between is one cell, whatever the robot's
    offset from the centre along that axis.
    """
    return float(cell_size)


def observe_walls(ranges, compass_deg, cell_size, half_width_deg=DEFAULT_HALF_WIDTH_DEG):
    """WallObservation from a FAIRIS-order range image taken at (about) a cell centre, by either
    robot generation's lidar layout (told apart by the ray count)."""
    ranges = np.asarray(ranges, dtype=float)
    if ranges.ndim != 1 or ranges.size < 4:
        raise ValueError('a lidar range image needs at least 4 rays, got shape %s' % (ranges.shape,))
    # NaN (a dropped ray) would poison the median; a missing return is the same as no hit.
    ranges = np.where(np.isnan(ranges), np.inf, ranges)
    rays = direction_rays(compass_deg, ranges.size, half_width_deg)
    distances = np.array([np.median(ranges[rays[d]]) if rays[d].size else np.inf for d in DIRECTIONS])
    return WallObservation(distances < wall_threshold(cell_size), distances)
