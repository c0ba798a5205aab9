"""Motion step of the grid filter: move every state by an odometry change, with Gaussian noise.

The odometry change (dx, dy) is in the robot frame, so each state moves by R(theta) (dx, dy) in
the world, theta its own mean heading (its bin's centre plus its offset, see
lab4.localization.belief), then every heading turns by dtheta. Each axis is moved by a 3-tap
kernel per state whose mean is the (fractional) shift and whose variance is the motion noise:
the taps are set by moment matching, so sub-cell motion is kept exactly on average and the
total probability is preserved. A motion too large for one 3-tap pass is split into equal
passes. The kernels move each state's probability and the first and second moments of its
heading together, so where states merge their heading is the moment-matched mixture.

A 3-tap kernel cannot be narrower than linear interpolation, whose variance is f (1 - f) for a
fractional shift f; that resampling spread stands in for the noise when it is the larger.

Turning is exact: the bins' heading offset takes the turn and no probability moves between
bins, so the 10-degree bins are not re-gridded (re-gridding a turn spread the heading by up to a
quarter of a bin, 5 degrees, every time); the rotation noise widens each state's heading.

The model moves a Belief: only its box, which first grows by the cells the kernels can reach,
so nothing is lost at the box's edge. What is pushed past the grid's own edge leaves the grid
and is dropped (the filter renormalises); the filter's grid carries a margin beyond the
reported area, so that only happens to belief far outside the area. A grid edge that kept what
crossed it (a wall) piled belief up in the edge cells.

Noise: translation_noise (m) is the standard deviation added per noise_distance driven,
rotation_noise (rad) per noise_angle turned and drift_noise (rad) of heading per noise_distance
driven; variances grow linearly with the motion (a random walk), so the spread per metre does not
depend on how the motion is chunked into steps.
"""
import math

import numpy as np

from lab4.localization.belief import from_moments


def tap_weights(shift, variance):
    """(w_minus, w_zero, w_plus) of the 3-tap kernel with mean `shift` and variance `variance`
    (cells, cells^2; shift may be an array, |shift| <= 1, kept in its dtype), the variance kept
    between the interpolation minimum |s| (1 - |s|) and the largest 3 taps can hold, 1 - s^2."""
    shift = np.asarray(shift)
    a = np.abs(shift)
    square = shift * shift
    second = np.minimum(np.maximum(variance, a - square), 1.0 - square) + square
    # Rounding can leave a side weight a hair below 0 where it should be 0.
    return (np.maximum((second - shift) * 0.5, 0.0), 1.0 - second,
            np.maximum((second + shift) * 0.5, 0.0))


def passes_needed(shift, variance):
    """Fewest equal passes whose 3-tap kernels carry `shift` (cells, max over headings) and
    `variance` (cells^2) in full and stay single-peaked: per pass, with s = shift/n and
    v = variance/n, s^2 + v <= 1 (weights >= 0) and <= (2 + |s|)/3 (centre weight not below
    the smaller side weight)."""
    n = 1
    while (shift / n) ** 2 + variance / n > min(1.0, (2.0 + abs(shift / n)) / 3.0):
        n += 1
    return n


class MotionNoise(object):
    """The odometry noise model (see the module docstring), shared with the particle filter."""

    def __init__(self, translation_noise=0.05, rotation_noise=math.radians(5.0),
                 noise_distance=0.1, noise_angle=math.radians(10.0),
                 drift_noise=math.radians(1.0)):
        for name, value in (('translation_noise', translation_noise),
                            ('rotation_noise', rotation_noise), ('drift_noise', drift_noise)):
            if not (math.isfinite(value) and value >= 0):
                raise ValueError('%s must be a finite number >= 0, got %r' % (name, value))
        for name, value in (('noise_distance', noise_distance), ('noise_angle', noise_angle)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError('%s must be a finite number > 0, got %r' % (name, value))
        self.translation_noise = translation_noise
        self.rotation_noise = rotation_noise
        self.noise_distance = noise_distance
        self.noise_angle = noise_angle
        self.drift_noise = drift_noise

    def translation_variance(self, distance):
        """Noise variance (m^2, per axis) for driving `distance` metres."""
        return self.translation_noise ** 2 * abs(distance) / self.noise_distance

    def rotation_variance(self, angle, distance=0.0):
        """Heading noise variance (rad^2) for turning by `angle` radians while driving
        `distance` metres."""
        return (self.rotation_noise ** 2 * abs(angle) / self.noise_angle
                + self.drift_noise ** 2 * abs(distance) / self.noise_distance)


class MotionModel(MotionNoise):
    """Applies odometry changes to a Belief over `grid`: a change (dx, dy, dtheta) is
    translate(dx, dy), then rotate(dtheta)."""

    def __init__(self, grid, translation_noise=0.05, rotation_noise=math.radians(5.0),
                 noise_distance=0.1, noise_angle=math.radians(10.0),
                 drift_noise=math.radians(1.0)):
        MotionNoise.__init__(self, translation_noise, rotation_noise, noise_distance,
                             noise_angle, drift_noise)
        self.grid = grid

    def translate(self, belief, dx, dy):
        """Move `belief` (in place) by driving (dx, dy) metres in the robot frame: each state
        along its own mean heading (its bin's centre plus its offset mu). The 3-tap kernels
        move each state's probability and the first and second moments of its heading together,
        so a state formed from several keeps their moment-matched heading."""
        g = self.grid
        distance = math.hypot(dx, dy)
        variance = self.translation_variance(distance) / g.cell ** 2
        n = passes_needed(distance / g.cell, variance)
        # Each pass reaches one cell further on either side.
        belief.pad(n, n)
        e, mu, var = belief.fields
        thetas = belief.thetas.astype(e.dtype)
        moments = np.stack([e, e * mu, e * (var + mu * mu)])
        for _ in range(n):
            for axis in (1, 2):
                # Each state's heading now: what a pass moved into it brought its own.
                theta = thetas + mu
                cos, sin = np.cos(theta), np.sin(theta)
                # World displacement of each state along this axis, in cells.
                shift = ((cos * dx - sin * dy) if axis == 1 else (sin * dx + cos * dy)) / (
                    g.cell * n)
                moments = self._pass(moments, axis, tap_weights(shift, variance / n))
                mass, first = moments[0], moments[1]
                mu = np.divide(first, mass, out=np.zeros_like(mass), where=mass > 0)
        # The floor (mu 0, floor_variance) is part of each state's mixture.
        if belief.floor:
            moments[0] += moments.dtype.type(belief.floor)
            moments[2] += moments.dtype.type(belief.floor * belief.floor_variance)
        belief.fields = from_moments(moments, belief.floor, belief.floor_variance)

    def rotate(self, belief, dtheta, distance=0.0):
        """Turn `belief` (in place) by dtheta radians while driving `distance` metres: the turn
        is exact (the bins' heading offset), the noise widens each state's heading."""
        belief.turn(dtheta, self.rotation_variance(dtheta, distance))

    @staticmethod
    def _pass(a, axis, weights):
        """One 3-tap pass along x (axis 1) or y (axis 2) of the stacked probability and heading
        moments `a`, each state's weights moving all three together:
        out[n] = w0[n] a[n] + w+[n-1] a[n-1] + w-[n+1] a[n+1]; what would leave is dropped."""
        w_minus, w_zero, w_plus = weights
        cut = (slice(None),) * axis
        head, tail = cut + (slice(1, None),), cut + (slice(None, -1),)
        out = a * w_zero
        out[head] += (a * w_plus)[tail]
        out[tail] += (a * w_minus)[head]
        return out
