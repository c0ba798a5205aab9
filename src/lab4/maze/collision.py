"""Collisions of the robot footprint, a disc, with wall rectangles and landmark cylinders.

The robot stops at contact: a step whose translation would overlap an obstacle is cut back to the
last overlap-free fraction (found by bisection), so the robot never passes through anything. A disc
turns freely in place, so only translation is ever cut. A contact is counted once, when a blocked
step follows an unblocked one; pushing on against the same wall does not count again.
"""
import math

import numpy as np

from lab4.maze.ray_casting import landmark_circles, wall_frames
from lab4.maze.robots import ROSBOT

# m, the RosBot's disc, the larger: a HamBot's collider and start check pass its own, while the
# world's grid tables (walls, moves, blocked cells) use this one for both robots, conservatively.
ROBOT_RADIUS = ROSBOT.footprint_radius
_BISECTIONS = 12        # a 32 ms step is at most 3.6 cm: this stops within 0.01 mm of contact


def obstacle_gaps(x, y, frames, circles):
    """(per wall, per landmark) arrays of distances from (x, y) to each wall rectangle and
    landmark circle (0 when inside)."""
    px, py = x - frames[:, 0], y - frames[:, 1]
    along = px * frames[:, 2] + py * frames[:, 3]
    across = np.abs(px * -frames[:, 3] + py * frames[:, 2])
    half = frames[:, 5]
    out_along = np.maximum(np.maximum(-half - along, along - frames[:, 4] - half), 0.0)
    walls = np.hypot(out_along, np.maximum(across - half, 0.0))
    landmarks = np.maximum(np.hypot(circles[:, 0] - x, circles[:, 1] - y) - circles[:, 2], 0.0)
    return walls, landmarks


def clearance(x, y, frames, circles):
    """Distance from (x, y) to the nearest wall rectangle or landmark circle (0 when inside)."""
    walls, landmarks = obstacle_gaps(x, y, frames, circles)
    return float(min(walls.min(initial=np.inf), landmarks.min(initial=np.inf)))


def footprint_overlaps(world, x, y, radius=ROBOT_RADIUS):
    """(wall indices, landmark indices) into world.walls / world.landmarks that a robot centred
    at (x, y) overlaps; touching is not overlapping, as for Collider."""
    walls, landmarks = obstacle_gaps(x, y, wall_frames(world.walls), landmark_circles(world.landmarks))
    return ([int(i) for i in np.flatnonzero(walls < radius)],
            [int(i) for i in np.flatnonzero(landmarks < radius)])


class Collider(object):
    """The obstacles of one world and the contact count of the robot moving among them."""

    def __init__(self, world, radius=ROBOT_RADIUS):
        self.radius = radius
        self.frames = wall_frames(world.walls)
        self.circles = landmark_circles(world.landmarks)
        self.count = 0
        self.in_contact = False
        self._last = (None, None, None)     # x, y and gap of the last gap() call

    def gap(self, x, y):
        # A step starts where the last one's final sample was (and an in-place turn samples
        # only there): reuse that gap.
        last_x, last_y, last_gap = self._last
        if x == last_x and y == last_y:
            return last_gap
        gap = clearance(x, y, self.frames, self.circles)
        self._last = (x, y, gap)
        return gap

    def move(self, x0, y0, x1, y1):
        """Where the robot ends moving from (x0, y0) towards (x1, y1); updates the contact count."""
        dx, dy = x1 - x0, y1 - y0
        # Far from everything no check is needed: the last gap computed, less the distance since,
        # bounds the gap here, and no point of the move is farther than its length from here.
        last_x, last_y, last_gap = self._last
        if last_gap is not None and (last_gap - math.hypot(x0 - last_x, y0 - last_y)
                                     - math.hypot(dx, dy) >= self.radius):
            self.in_contact = False
            return x0 + dx, y0 + dy, False       # as the checked path ends: x0 + 1.0 * dx
        start_gap = self.gap(x0, y0)
        if start_gap < self.radius:
            # Already overlapping (teleported there): only moves that back out are allowed.
            blocked = self.gap(x1, y1) <= start_gap
            end = 0.0 if blocked else 1.0
        else:
            # Sample the path at most half a radius apart so no wall is jumped over, then bisect
            # between the last free sample and the first blocked one.
            n = max(1, int(math.ceil(math.hypot(dx, dy) / (0.5 * self.radius))))
            hit = next((k for k in range(1, n + 1)
                        if self.gap(x0 + k / n * dx, y0 + k / n * dy) < self.radius), None)
            blocked = hit is not None
            end = 1.0
            if blocked:
                lo, hi = (hit - 1.0) / n, float(hit) / n
                for _ in range(_BISECTIONS):
                    mid = 0.5 * (lo + hi)
                    if self.gap(x0 + mid * dx, y0 + mid * dy) >= self.radius:
                        lo = mid
                    else:
                        hi = mid
                end = lo
        if blocked and not self.in_contact:
            self.count += 1
        self.in_contact = blocked
        return x0 + end * dx, y0 + end * dy, blocked
