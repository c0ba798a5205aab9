"""Measurement model: P(z | state) for AprilTag detections, over the grid's states and at poses.

Model: each detection (robot frame) gives a range rho and a bearing b to a tag of known world
position; both carry Gaussian noise (the SPEC's range and bearing model). For the state
(cell i, j; heading theta) the expected range depends only on the cell, and the bearing matches
when theta = beta_ij - b, beta_ij being the world direction from the cell to the tag. So

    P(z | i, j, theta) = [eps + (1 - eps) N(r_ij - rho; sigma_r)]
                         * [eps + (1 - eps) N(theta - (beta_ij - b); sigma_b)]

with Gaussians of peak 1 (the filter normalises the posterior). eps (the outlier probability,
for the range and the bearing each) keeps one bad detection from zeroing the belief. On the grid
a state's heading is itself a Gaussian N(bin centre + mu, tau^2) (lab4.localization.belief): the
bearing factor is then that Gaussian's marginal, N(...; sqrt(sigma_b^2 + tau^2)) scaled by
sigma_b / sqrt(sigma_b^2 + tau^2), and the state's heading takes the Kalman update. r_ij and
beta_ij depend only on the map and are computed once per tag seen; the range factors of one
array are multiplied at (nx, ny) size and spread over the headings once.

Why not a world-position Gaussian (P_world = T + R P_robot scored against the tag): it factorises
into fast outer products, but with one isotropic sigma it must either trust the bearing of far tags
as much as their range (5 deg at 3 m is 26 cm) or blur the range; range and bearing keep both.
"""
import math

import numpy as np

# Gaussian values below this are set to 0: float32 denormals are slow.
TINY = 1e-30
# Gaussian exponents are kept above this, for the same reason (exp(-80) = 1.8e-35 is normal).
LOWEST = -80.0
# The outlier part of the range factor is a uniform density over 0..MAX_RANGE (m): a tag farther
# than this could not be read (lab4.bag's farthest detection is 5.2 m).
MAX_RANGE = 10.0


def _floored(gaussian, eps):
    gaussian[gaussian < TINY] = 0.0
    return eps + (1.0 - eps) * gaussian


class DetectionModel(object):
    """P(z | pose) of a detection of one of `tags` (id -> world x, y, z): the range and bearing
    factors above, at continuous poses (the particle filter's) and as a density."""

    def __init__(self, tags, range_noise=0.05, bearing_noise=math.radians(5.0),
                 outlier_probability=1e-3):
        for name, value in (('range_noise', range_noise), ('bearing_noise', bearing_noise)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError('%s must be a finite number > 0, got %r' % (name, value))
        if not 0.0 <= outlier_probability < 1.0:
            raise ValueError('outlier_probability must be in [0, 1), got %r' % outlier_probability)
        self.range_noise = range_noise
        self.bearing_noise = bearing_noise
        self.outlier = outlier_probability
        self.tags = dict(tags)

    def at_poses(self, x, y, theta, detections):
        """Product over the detections (known ids) of P(z | pose) at the poses (x, y, theta)
        (arrays of one shape)."""
        out = np.ones(np.shape(x))
        for tag_id, dx, dy, _ in detections:
            tx, ty = self.tags[tag_id][:2]
            ranges = np.hypot(tx - x, ty - y)
            off = np.angle(np.exp(1j * (np.arctan2(ty - y, tx - x) - math.atan2(dy, dx) - theta)))
            out *= _floored(np.exp(-0.5 * ((ranges - math.hypot(dx, dy)) / self.range_noise) ** 2),
                            self.outlier)
            out *= _floored(np.exp(-0.5 * (off / self.bearing_noise) ** 2), self.outlier)
        return out

    def log_normaliser(self):
        """log of the integral of one detection's P(z | state) over the range (0..MAX_RANGE) and
        the bearing (a full turn): subtracting it per detection turns the peak-1 factors into a
        probability density, so likelihoods under different noise values can be compared."""
        root = math.sqrt(2.0 * math.pi)
        return (math.log(self.outlier * MAX_RANGE + (1.0 - self.outlier) * root * self.range_noise)
                + math.log(self.outlier * 2.0 * math.pi
                           + (1.0 - self.outlier) * root * self.bearing_noise))


class MeasurementModel(DetectionModel):
    """P(z | state) over the states of `grid` (the cells of a window, every heading bin), for
    states whose heading is a Gaussian N(bin centre + mu, tau^2) (lab4.localization.belief)."""

    def __init__(self, grid, tags, range_noise=0.05, bearing_noise=math.radians(5.0),
                 outlier_probability=1e-3, dtype=np.float32):
        DetectionModel.__init__(self, tags, range_noise, bearing_noise, outlier_probability)
        self.grid = grid
        self.dtype = dtype
        self._geometry = {}

    def geometry(self, tag_id):
        """(range from each cell centre to the tag, direction to it (rad)), both (nx, ny);
        computed when the tag is first seen (a bag sees few of a map's tags)."""
        if tag_id not in self._geometry:
            g = self.grid
            tx, ty = self.tags[tag_id][:2]
            dx, dy = tx - g.xs[:, None], ty - g.ys[None, :]
            self._geometry[tag_id] = (np.hypot(dx, dy).astype(self.dtype),
                                      np.arctan2(dy, dx).astype(self.dtype))
        return self._geometry[tag_id]

    def floor_bound(self, detections, variance):
        """An upper bound of the sum over every state of the grid of P(z | state) for states of
        heading offset 0 and variance `variance` (the floor's): the range factors' product
        summed over the cells, times the largest sum over the bins of one detection's bearing
        factor (each factor is at most 1, so the other detections' bearing factors only lower
        it)."""
        ranges = None
        for tag_id, x, y, _ in detections:
            distance = self.geometry(tag_id)[0]
            z = (distance - math.hypot(x, y)) / self.range_noise
            factor = np.exp(np.maximum(-0.5 * z * z, LOWEST)) * (1.0 - self.outlier) + self.outlier
            ranges = factor if ranges is None else ranges * factor
        spread = math.sqrt(variance + self.bearing_noise ** 2)
        # Sum over bins of a peak-(sigma_b / spread) Gaussian: at most one bin's worth plus the
        # integral over the bins' spacing.
        peak = self.bearing_noise / spread
        bins = peak * (1.0 + math.sqrt(2.0 * math.pi) * spread / self.grid.bin_width)
        return float(ranges.sum(dtype=np.float64)) * (
            self.grid.nk * self.outlier + (1.0 - self.outlier) * bins)

    def update(self, detections, window, thetas, mu, var):
        """Score the known-id detections over the cells window = (i0, i1, j0, j1) and every
        bin (centre headings `thetas`), for states of heading offset mu and variance var (box
        arrays). Returns (the product of P(z | state), or None when no detection has a known
        id; the heading mu, tau^2 after the detections; number used; number unknown).

        Per detection the bearing factor is the Gaussian of the needed heading under
        N(mu, tau^2 + sigma_b^2), scaled so that a state of tau = 0 peaks at 1, and the heading
        takes the Kalman update with that detection (weighted by the chance r that it is not
        an outlier): each state's heading moves towards what the detection says. The update is
        the moment-matched mixture of the updated (r) and the untouched (1 - r) heading."""
        i0, i1, j0, j1 = window
        t = self.dtype
        sigma2 = t(self.bearing_noise ** 2)
        eps, keep = t(self.outlier), t(1.0 - self.outlier)
        turn, per_turn = t(2.0 * math.pi), t(0.5 / math.pi)
        thetas = thetas.astype(t)
        used = unknown = 0
        ranges = out = None
        for tag_id, x, y, _ in detections:
            if tag_id not in self.tags:
                unknown += 1
                continue
            distance, direction = (a[i0:i1, j0:j1] for a in self.geometry(tag_id))
            z = (distance - t(math.hypot(x, y))) * t(1.0 / self.range_noise)
            factor = np.exp(np.maximum(z * z * t(-0.5), t(LOWEST))) * keep + eps
            # The range factors are (nx, ny): multiply them together and spread them over the
            # headings once, after the last detection.
            ranges = factor if ranges is None else ranges * factor
            # Heading that sees the tag at its bearing, less each state's mean heading.
            off = (direction - t(math.atan2(y, x)))[:, :, None] - thetas - mu
            off -= np.rint(off * per_turn) * turn
            inverse = t(1.0) / (var + sigma2)
            ratio = sigma2 * inverse
            gaussian = np.exp(np.maximum(off * off * inverse * t(-0.5), t(LOWEST)))
            gaussian *= np.sqrt(ratio)
            bearing = gaussian * keep + eps
            r = gaussian * keep / bearing
            kalman = t(1.0) - ratio
            step = kalman * off
            mu = mu + r * step
            var = var - var * (r * kalman) + (r - r * r) * (step * step)
            out = bearing if out is None else out * bearing
            used += 1
        if used:
            out *= ranges[:, :, None]
        return out, mu, var, used, unknown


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

