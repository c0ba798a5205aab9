"""Measurement step of the grid filter: P(z | state) for AprilTag detections, at every state.

Model: each detection (robot frame) gives a range rho and a bearing b to a tag of known world
position; both carry Gaussian noise (the SPEC's range and bearing model). For the state
(cell i, j; heading bin k) the expected range depends only on the cell, and the bearing matches
when theta_k = beta_ij - b, beta_ij being the world direction from the cell to the tag. So

    P(z | i, j, k) = [eps + (1 - eps) N(r_ij - rho; sigma_r)]
                     * [eps + (1 - eps) N(theta_k - (beta_ij - b); sigma_b)]

The range factor is an (nx, ny) array; the heading factor is read from a precomputed table
(angle -> Gaussian over the heading bins, 0.1 degree steps) with one gather per detection. r_ij
and beta_ij depend only on the map and are computed once per tag. eps (the outlier probability,
for the range and the bearing each) keeps one bad detection from zeroing the belief; it is part of
the table and of the range factor, so a detection costs one gather and one multiply over the grid
(the range factors of one array are multiplied at (nx, ny) size and spread over headings once).
Gaussians are unnormalised (peak 1); the filter normalises the posterior.

Why not a world-position Gaussian (P_world = T + R P_robot scored against the tag): it factorises
into fast outer products, but with one isotropic sigma it must either trust the bearing of far tags
as much as their range (5 deg at 3 m is 26 cm) or blur the range; range and bearing keep both.
"""
import math

import numpy as np

# Gaussian values below this are set to 0: float32 denormals are slow.
TINY = 1e-30


def _floored(gaussian, eps):
    gaussian[gaussian < TINY] = 0.0
    return eps + (1.0 - eps) * gaussian


class MeasurementModel(object):
    """Likelihood arrays of shape grid.shape for detections of `tags` (id -> world x, y, z)."""

    def __init__(self, grid, tags, range_noise=0.05, bearing_noise=math.radians(5.0),
                 outlier_probability=1e-3, bearing_resolution=math.radians(0.1), dtype=np.float32):
        for name, value in (('range_noise', range_noise), ('bearing_noise', bearing_noise),
                            ('bearing_resolution', bearing_resolution)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError('%s must be a finite number > 0, got %r' % (name, value))
        if not 0.0 <= outlier_probability < 1.0:
            raise ValueError('outlier_probability must be in [0, 1), got %r' % outlier_probability)
        self.grid = grid
        self.range_noise = range_noise
        self.bearing_noise = bearing_noise
        self.outlier = outlier_probability
        self.dtype = dtype
        self.tags = dict(tags)
        self.row = {tag_id: n for n, tag_id in enumerate(sorted(self.tags))}
        txy = np.array([self.tags[t][:2] for t in sorted(self.tags)], dtype=float).reshape(-1, 2)
        dx = txy[:, 0, None, None] - grid.xs[None, :, None]
        dy = txy[:, 1, None, None] - grid.ys[None, None, :]
        self.ranges = np.hypot(dx, dy)
        self.steps = int(round(2.0 * math.pi / bearing_resolution))
        self.step = 2.0 * math.pi / self.steps
        # Direction from each cell to each tag, in table steps.
        self.directions = np.arctan2(dy, dx) / self.step
        angles = np.arange(self.steps)[:, None] * self.step - grid.thetas[None, :]
        off = np.angle(np.exp(1j * angles))
        self.table = _floored(np.exp(-0.5 * (off / bearing_noise) ** 2), self.outlier).astype(dtype)
        self._buffer = None

    def likelihood(self, detections, out=None):
        """Product over the known-id detections of P(z | state), as an array of grid.shape.

        Returns (array or None when no detection has a known id, number used, number unknown).
        `out` (an array of grid.shape and this model's dtype) receives the result when given."""
        used = unknown = 0
        ranges = None
        for tag_id, x, y, _ in detections:
            if tag_id not in self.row:
                unknown += 1
                continue
            n = self.row[tag_id]
            factor = _floored(
                np.exp(-0.5 * ((self.ranges[n] - math.hypot(x, y)) / self.range_noise) ** 2),
                self.outlier)
            # The range factors are (nx, ny): multiply them together and spread them over the
            # headings once, after the last detection.
            ranges = factor if ranges is None else ranges * factor
            index = np.rint(self.directions[n] - math.atan2(y, x) / self.step).astype(np.intp)
            index %= self.steps
            if out is None:
                out = np.empty(self.grid.shape, dtype=self.dtype)
            # The first detection's heading factor goes straight into `out`, later ones are
            # multiplied in.
            term = out if used == 0 else self._scratch()
            np.take(self.table, index, axis=0, out=term)
            if term is not out:
                out *= term
            used += 1
        if used:
            ranges[ranges < TINY] = 0.0
            out *= ranges.astype(self.dtype)[:, :, None]
        return (out if used else None), used, unknown

    def _scratch(self):
        if self._buffer is None:
            self._buffer = np.empty(self.grid.shape, dtype=self.dtype)
        return self._buffer


def to_frame(pose, detections):
    """Detections (id, x, y, z) seen from `pose` (x, y, theta) expressed in the frame the pose is
    given in: P' = T + R P for each (x, y); z is kept."""
    px, py, pt = pose
    c, s = math.cos(pt), math.sin(pt)
    return [(tag_id, px + c * x - s * y, py + s * x + c * y, z) for tag_id, x, y, z in detections]


def reprojection_residuals(pose, detections, tags):
    """Tag reprojection residual (m, in x-y) of each known-id detection seen from world `pose`:
    the distance from where the pose puts the tag to where the map has it."""
    return [math.hypot(x - tags[tag_id][0], y - tags[tag_id][1])
            for tag_id, x, y, _ in to_frame(pose, detections) if tag_id in tags]

