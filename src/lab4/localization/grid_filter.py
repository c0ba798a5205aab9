"""The 3-D histogram (discrete Bayes) filter: grid belief, motion and measurement steps, estimate.

Odometry is accumulated. The belief array is moved (re-gridded with noise, see motion_model) once
the accumulated translation reaches `translation_step` or the rotation `rotation_step`, by both
together. Until then the motion not yet applied is kept exactly as a relative pose
`pending` (odometry now, seen from the odometry pose the belief was last moved to): a state s of
the belief stands for the robot pose s (+) pending. A measurement is therefore scored at
s (+) pending, by expressing its detections in the frame of s (detection P becomes
pending (+) P), which is exact for the deterministic part of the motion and costs nothing; only
the motion noise waits for the next flush. Every flush and every measurement is a step.

Estimate: the most likely state, or the probability-weighted mean of the states around it
(`estimate: mean`, a 3 x 3 x 3 window, circular mean in heading), composed with `pending`.

Collapse guard: a measurement whose posterior sums to 0 (or below the dtype's smallest normal
number, which cannot be normalised) or is not finite (a wrong map, an
impossible detection, outlier_probability 0) is skipped: the belief stays, the event is counted
and reported through `warn`. After every measurement `belief_floor` of the mass is spread evenly
over the grid: it keeps every state reachable again (a wrong lock can recover) and keeps float32
values far from the slow denormal range.
"""
import math
import time
from collections import namedtuple

import numpy as np

from lab4.common.pose2d import between, compose
from lab4.localization.bag_reader import OdomEvent
from lab4.localization.grid import GridError
from lab4.localization.measurement_model import MeasurementModel, reprojection_residuals, to_frame
from lab4.localization.motion_model import MotionModel

# lab4.bag's start in the tag map's world frame (x m, y m, heading rad), and with the heading in
# degrees as the command lines take it.
START = (1.65, 0.15, math.radians(90.0))
START_DEG = (START[0], START[1], math.degrees(START[2]))
ESTIMATES = ('mean', 'cell')

# kind: 'motion' or 'measurement'; stamp: s; index: 1-based (i, j, k) of the most likely cell;
# pose: (x, y, theta) world estimate; probability: of the most likely cell; odom: (x, y, yaw) as
# in /odom; odom_world: odometry alone in the world (start (+) odom); detections: the robot-frame
# (id, x, y, z) of a measurement step, None for a motion step; prior: the world estimate of a
# measurement step's prior (the belief before this step's detections were scored), None for a
# motion step.
Step = namedtuple('Step', 'kind stamp index pose probability odom odom_world detections prior',
                  defaults=(None,))


def _gaussian(values, centre, sigma):
    """Unnormalised Gaussian weights, peak 1 at the value nearest `centre` even for sigma -> 0."""
    d2 = (np.asarray(values) - centre) ** 2
    return np.exp(-(d2 - d2.min()) / (2.0 * max(sigma, 1e-9) ** 2))


class GridFilter(object):
    """The filter over `grid` with the tag map `tags` (id -> (x, y, z) world)."""

    def __init__(self, grid, tags, initial_pose='known', start=START, initial_sigma_xy=0.05,
                 initial_sigma_theta=math.radians(5.0), translation_noise=0.05,
                 rotation_noise=math.radians(5.0), noise_distance=0.1,
                 noise_angle=math.radians(10.0), drift_noise=math.radians(1.0),
                 translation_step=0.06,
                 rotation_step=math.radians(7.0), range_noise=0.05,
                 bearing_noise=math.radians(5.0), outlier_probability=1e-3, belief_floor=1e-6,
                 estimate='mean', dtype=np.float32, warn=None):
        if initial_pose not in ('known', 'unknown'):
            raise ValueError('initial_pose must be known or unknown, got %r' % (initial_pose,))
        if estimate not in ESTIMATES:
            raise ValueError('estimate must be one of %s, got %r' % ('/'.join(ESTIMATES), estimate))
        if not (translation_step > 0 and rotation_step > 0):
            raise ValueError('translation_step and rotation_step must be > 0, got %r, %r'
                             % (translation_step, rotation_step))
        if not 0.0 <= belief_floor < 1.0:
            raise ValueError('belief_floor must be in [0, 1), got %r' % (belief_floor,))
        self.grid = grid
        self.tags = dict(tags)
        self.start = tuple(float(v) for v in start)
        if not grid.contains(self.start[0], self.start[1]):
            raise GridError('start pose (%.3f, %.3f) is outside the grid x %g..%g, y %g..%g m'
                            % (self.start[0], self.start[1], grid.x_min, grid.x_max,
                               grid.y_min, grid.y_max))
        self.initial_pose = initial_pose
        self.estimate_mode = estimate
        self.floor = belief_floor
        self.warn = warn or (lambda message: None)
        self.translation_step = translation_step
        self.rotation_step = rotation_step
        self.motion = MotionModel(grid, translation_noise, rotation_noise, noise_distance,
                                  noise_angle, drift_noise)
        self.measurement_model = MeasurementModel(grid, self.tags, range_noise, bearing_noise,
                                                  outlier_probability, dtype=dtype)
        self.belief = self._prior(initial_sigma_xy, initial_sigma_theta, dtype)
        self._likelihood = np.empty(grid.shape, dtype=dtype)
        # The odometry pose the belief was last moved to, and the latest odometry pose.
        self.anchor = (0.0, 0.0, 0.0)
        self.odom = (0.0, 0.0, 0.0)
        self.counts = dict(steps=0, motion=0, measurement=0, detections=0, unknown_tags=0,
                           no_known_tag=0, collapsed=0)
        self.seconds = dict(motion=0.0, measurement=0.0)
        self.unknown_ids = set()

    def _prior(self, sigma_xy, sigma_theta, dtype):
        g = self.grid
        if self.initial_pose == 'unknown':
            return np.full(g.shape, 1.0 / g.size, dtype=dtype)
        sx, sy, st = self.start
        px = _gaussian(g.xs, sx, sigma_xy)
        py = _gaussian(g.ys, sy, sigma_xy)
        heading_error = np.angle(np.exp(1j * (g.thetas - st)))
        pk = _gaussian(heading_error, 0.0, sigma_theta)
        prior = px[:, None, None] * py[None, :, None] * pk[None, None, :]
        return (prior / prior.sum()).astype(dtype)

    @property
    def pending(self):
        """Odometry not yet applied to the belief: the latest odometry seen from the anchor."""
        return between(self.anchor, self.odom)

    def odometry(self, stamp, x, y, yaw):
        """Take an odometry pose; return the motion Step if it moved the belief, else None."""
        self.odom = (x, y, yaw)
        dx, dy, dtheta = self.pending
        distance = math.hypot(dx, dy)
        if not (distance >= self.translation_step or abs(dtheta) >= self.rotation_step):
            return None
        started = time.perf_counter()
        # Turning is applied with every flush, even a small one: the heading's spread then grows
        # while driving too, so measurements can pull a drifting heading back (docs/localization.md).
        if distance:
            self.belief = self.motion.translate(self.belief, dx, dy)
        self.belief = self.motion.rotate(self.belief, dtheta, distance)
        self.anchor = self.odom
        self.counts['motion'] += 1
        self.seconds['motion'] += time.perf_counter() - started
        return self._step('motion', stamp, None)

    def measurement(self, stamp, detections):
        """Take one detection array (robot frame); return the measurement Step, or None when it
        had no known tag or was skipped by the collapse guard."""
        started = time.perf_counter()
        try:
            prior = self.estimate()[1]
            updated = self._update(stamp, detections)
        finally:
            self.seconds['measurement'] += time.perf_counter() - started
        return self._step('measurement', stamp, tuple(detections), prior) if updated else None

    def _update(self, stamp, detections):
        """Score `detections` into the belief; False when it had no known tag or collapsed."""
        seen = to_frame(self.pending, detections)
        likelihood, used, unknown = self.measurement_model.likelihood(seen, out=self._likelihood)
        self.counts['unknown_tags'] += unknown
        self.counts['detections'] += used
        if unknown:
            new = sorted({d[0] for d in detections if d[0] not in self.tags} - self.unknown_ids)
            if new:
                self.warn('%.3f: tag id(s) %s not in the map: their detections are skipped and '
                          'counted' % (stamp, ', '.join(map(str, new))))
                self.unknown_ids.update(new)
        if likelihood is None:
            self.counts['no_known_tag'] += 1
            return False
        posterior = np.multiply(self.belief, likelihood, out=likelihood)
        total = float(posterior.sum())
        # Below the smallest normal number 1 / total overflows the dtype (inf, then NaN belief).
        if not (math.isfinite(total) and total > np.finfo(posterior.dtype).tiny):
            self.counts['collapsed'] += 1
            self.warn('%.3f: measurement of tags %s fits no state of the belief (posterior sum %r);'
                      ' skipped' % (stamp, [d[0] for d in detections], total))
            return False
        posterior *= posterior.dtype.type((1.0 - self.floor) / total)
        if self.floor:
            posterior += posterior.dtype.type(self.floor / self.grid.size)
        # Swap buffers: the old belief becomes the next likelihood's scratch space.
        self._likelihood, self.belief = self.belief, posterior
        self.counts['measurement'] += 1
        return True

    def run(self, events):
        """Feed bag events (OdomEvent / TagEvent) in order; yield every Step."""
        for event in events:
            if isinstance(event, OdomEvent):
                step = self.odometry(event.stamp, event.x, event.y, event.yaw)
            else:
                step = self.measurement(event.stamp, event.tags)
            if step is not None:
                yield step

    def estimate(self):
        """(1-based index of the most likely cell, world pose estimate, its probability), now."""
        g = self.grid
        flat = int(self.belief.argmax())
        i, j, k = np.unravel_index(flat, g.shape)
        # The belief sums to 1: measurements normalise it and motion preserves the total.
        probability = float(self.belief.flat[flat])
        centre = tuple(float(v) for v in g.pose(i, j, k))
        local = self._window_mean(i, j, k) if self.estimate_mode == 'mean' else centre
        pending = self.pending
        now = compose(centre, pending)
        index = tuple(int(v) for v in g.one_based(*g.clipped_index(*now)))
        x, y, theta = compose(local, pending)
        return index, (x, y, math.atan2(math.sin(theta), math.cos(theta))), probability

    def _window_mean(self, i, j, k):
        """Probability-weighted mean pose of the 3 x 3 x 3 states around (i, j, k)."""
        g = self.grid
        i0, i1 = max(i - 1, 0), min(i + 2, g.nx)
        j0, j1 = max(j - 1, 0), min(j + 2, g.ny)
        ks = np.arange(k - 1, k + 2) % g.nk
        w = self.belief[i0:i1, j0:j1][:, :, ks].astype(np.float64)
        w /= w.sum()
        x = float(np.dot(w.sum(axis=(1, 2)), g.xs[i0:i1]))
        y = float(np.dot(w.sum(axis=(0, 2)), g.ys[j0:j1]))
        wk = w.sum(axis=(0, 1))
        theta = math.atan2(np.dot(wk, np.sin(g.thetas[ks])), np.dot(wk, np.cos(g.thetas[ks])))
        return x, y, theta

    def belief_xy(self):
        """The belief summed over heading, shape (nx, ny)."""
        # einsum's summing loop is several times faster than sum(axis=2) on the innermost axis.
        return np.einsum('ijk->ij', self.belief)

    def _step(self, kind, stamp, detections, prior=None):
        self.counts['steps'] += 1
        index, pose, probability = self.estimate()
        return Step(kind, stamp, index, pose, probability, self.odom,
                    compose(self.start, self.odom), detections, prior)


# (median, p95) tag reprojection residuals (m) of the posterior estimate (which has already
# used the detection it scores), of the prior estimate (predictive: each detection scored before
# its own update, the honest figure) and of odometry alone.
ResidualSummary = namedtuple('ResidualSummary', 'posterior predictive odometry')


class Residuals(object):
    """Tag reprojection residuals of the measurement steps: for the estimate after the step
    (posterior), before it (predictive) and for odometry alone."""

    def __init__(self, tags):
        self.tags = tags
        self.posterior = []
        self.predictive = []
        self.odometry = []

    def add(self, step):
        if step.detections is not None:
            for values, pose in ((self.posterior, step.pose), (self.predictive, step.prior),
                                 (self.odometry, step.odom_world)):
                values.extend(reprojection_residuals(pose, step.detections, self.tags))

    @staticmethod
    def _stats(values):
        if not values:
            return float('nan'), float('nan')
        return float(np.median(values)), float(np.percentile(values, 95))

    def summary(self):
        """ResidualSummary of (median, p95) pairs, metres."""
        return ResidualSummary(*(self._stats(v) for v in
                                 (self.posterior, self.predictive, self.odometry)))
