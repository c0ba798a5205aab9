"""A plain AMCL-style particle filter over the same bag, motion noise and detection model.

The baseline the grid filter is measured against (`benchmark`, `evaluate`): `particles` poses
(x, y, theta) with weights. A flushed odometry change moves every particle exactly by the change
in its own frame plus Gaussian noise with the grid filter's variances (MotionNoise); a detection
array multiplies the weights by P(z | particle (+) pending) (DetectionModel, the grid's factors at
continuous poses); low-variance (systematic) resampling when the effective sample size falls
below half the particles. The estimate is the weighted mean (circular in heading); its
"probability" is the weight of the particles in the estimate's cell. Every draw comes from
`seed`: the same bag gives the same series. Odometry accumulation, steps and the collapse guard
(every weight 0) are the Localizer's, as for the grid filter.
"""
import math

import numpy as np

from lab4.common.memory_limit import require_memory
from lab4.localization.localizer import START, Localizer
from lab4.localization.measurement_model import DetectionModel
from lab4.localization.motion_model import MotionNoise


# Memory a particle certainly takes: x, y, theta and weight as float64.
PARTICLE_BYTES = 32


class ParticleFilter(Localizer):
    """The particle filter over the reported `grid` (printed cells, global-mode area)."""

    def __init__(self, grid, tags, initial_pose='known', start=START, initial_sigma_xy=0.05,
                 initial_sigma_theta=math.radians(5.0), translation_noise=0.05,
                 rotation_noise=math.radians(5.0), noise_distance=0.1,
                 noise_angle=math.radians(10.0), drift_noise=math.radians(1.0),
                 translation_step=0.06, rotation_step=math.radians(7.0), range_noise=0.05,
                 bearing_noise=math.radians(5.0), outlier_probability=1e-3, belief_floor=None,
                 estimate=None, estimate_window=None, estimate_window_angle=None, margin=None,
                 active_threshold=None, recovery_alpha_slow=None, recovery_alpha_fast=None,
                 recovery_ratio=None,
                 particles=2000, seed=0, warn=None):
        """Takes GridFilter's keyword arguments (settings.filter_arguments); belief_floor,
        estimate, estimate_window(_angle), margin, active_threshold and the recovery_ ones are
        the grid's and unused (this baseline has no kidnap recovery)."""
        if initial_pose not in ('known', 'unknown'):
            raise ValueError('initial_pose must be known or unknown, got %r' % (initial_pose,))
        if int(particles) != particles or particles < 1:
            raise ValueError('particles must be a positive integer, got %r' % (particles,))
        require_memory(PARTICLE_BYTES * int(particles), 'the particle filter of %d particles' % particles)
        Localizer.__init__(self, grid, tags, start, translation_step, rotation_step, warn)
        self.noise = MotionNoise(translation_noise, rotation_noise, noise_distance, noise_angle,
                                 drift_noise)
        self.model = DetectionModel(self.tags, range_noise, bearing_noise, outlier_probability)
        self.rng = np.random.default_rng(seed)
        n = int(particles)
        if initial_pose == 'unknown':
            self.x = self.rng.uniform(grid.x_min, grid.x_max, n)
            self.y = self.rng.uniform(grid.y_min, grid.y_max, n)
            self.theta = self.rng.uniform(-math.pi, math.pi, n)
        else:
            self.x = self.start[0] + initial_sigma_xy * self.rng.standard_normal(n)
            self.y = self.start[1] + initial_sigma_xy * self.rng.standard_normal(n)
            self.theta = self.start[2] + initial_sigma_theta * self.rng.standard_normal(n)
        self.weights = np.full(n, 1.0 / n)

    def _move(self, dx, dy, dtheta, distance):
        n = len(self.x)
        c, s = np.cos(self.theta), np.sin(self.theta)
        sigma_xy = math.sqrt(self.noise.translation_variance(distance))
        sigma_theta = math.sqrt(self.noise.rotation_variance(dtheta, distance))
        noise = self.rng.standard_normal((3, n))
        self.x = self.x + c * dx - s * dy + sigma_xy * noise[0]
        self.y = self.y + s * dx + c * dy + sigma_xy * noise[1]
        self.theta = self.theta + dtheta + sigma_theta * noise[2]

    def _update(self, stamp, seen):
        likelihood = self.model.at_poses(self.x, self.y, self.theta, seen)
        weighted = self.weights * likelihood
        total = float(weighted.sum())
        if not (math.isfinite(total) and total > 0.0):
            self._collapsed(stamp, seen, total)
            return False
        self.log_likelihood += math.log(total) - len(seen) * self.model.log_normaliser()
        self.weights = weighted / total
        if 1.0 / float(np.dot(self.weights, self.weights)) < 0.5 * len(self.weights):
            self._resample()
        return True

    def _resample(self):
        """Low-variance resampling: one random offset, n evenly spaced pointers."""
        n = len(self.weights)
        pointers = (self.rng.random() + np.arange(n)) / n
        chosen = np.minimum(np.searchsorted(np.cumsum(self.weights), pointers), n - 1)
        self.x, self.y, self.theta = self.x[chosen], self.y[chosen], self.theta[chosen]
        self.weights = np.full(n, 1.0 / n)

    def _belief_estimate(self):
        w = self.weights
        x, y = float(np.dot(w, self.x)), float(np.dot(w, self.y))
        theta = math.atan2(float(np.dot(w, np.sin(self.theta))),
                           float(np.dot(w, np.cos(self.theta))))
        g = self.grid
        i, j, k = (np.floor((self.x - g.x_min) / g.cell), np.floor((self.y - g.y_min) / g.cell),
                   g.heading_bin(self.theta))
        mine = ((i == math.floor((x - g.x_min) / g.cell)) & (j == math.floor((y - g.y_min) / g.cell))
                & (k == g.heading_bin(theta)))
        pose = (x, y, theta)
        return pose, pose, float(w[mine].sum())
