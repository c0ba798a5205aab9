"""The 3-D histogram (discrete Bayes) filter: grid belief, motion and measurement steps, estimate.

Grids: `grid` is the reported one (the assignment's 10 x 8 m, cells 1..100 x 1..80), the filter
runs on `states`, the same grid with `margin` metres more on every side. Belief that drifts past
the reported edge keeps its shape there instead of piling up in the edge cells; the printed cell
is clipped to the reported grid (an estimate in the margin prints the nearest edge cell, its
metric pose is not clipped), and belief_xy() is the reported part. What leaves `states` is
dropped and the rest renormalised.

Belief (lab4.localization.belief): a probability per (x, y, heading bin) state, each state's
heading a Gaussian within its bin (mean and variance), stored as a uniform floor plus an active
box, cropped after every step to the states above `active_threshold` times the peak plus
`active_margin` metres, so a step costs the belief's support, not the grid.
`active_threshold: 0` keeps the box the whole grid: the dense filter. Global mode starts from a
box over the whole reported area, which shrinks once the belief concentrates.

Steps and odometry accumulation: lab4.localization.localizer. Motion: motion_model. Measurement:
measurement_model, over the box. States outside the box hold the floor alone; their share of the
posterior is at most floor x (states outside) / (the box's posterior sum), or floor x the
measurement's likelihood summed over the grid (MeasurementModel.floor_bound), and when neither
bound is below SPARSE_TOLERANCE (a measurement the box explains badly: the filter may be lost)
the box becomes the whole grid for this measurement, which then is the dense filter's update.

Estimate: the most likely state (at its own mean heading), or the probability-weighted mean of
the states around it (`estimate: mean`: the cells within `estimate_window` metres, at least
one, and the neighbouring heading bins; circular mean of their headings), composed with
`pending`. A window in metres, not in cells, keeps the mean a mean at fine resolutions (3 x 3
cells of 5 cm cut the belief's tails and made it the mode); a window, not the whole box, keeps
a second hypothesis of global mode out of it.

Collapse guard: a measurement whose posterior sums to 0 (or below the dtype's smallest normal
number, which cannot be normalised) or is not finite (a wrong map, an
impossible detection, outlier_probability 0) is skipped: the belief stays, the event is counted
and reported through `warn`. After every measurement `belief_floor` of the mass is spread evenly
over the grid: it keeps every state reachable again (a wrong lock can recover) and keeps float32
values far from the slow denormal range.
"""
import math

import numpy as np

from lab4.localization.belief import Belief
from lab4.localization.localizer import (START, START_DEG, Localizer, Residuals,  # noqa: F401
                                         ResidualSummary, Step)
from lab4.localization.measurement_model import TINY, MeasurementModel
from lab4.localization.motion_model import MotionModel

ESTIMATES = ('mean', 'cell')
# Largest share of a measurement's posterior that the states outside the box could hold before
# the update runs over the whole grid instead (see the module docstring).
SPARSE_TOLERANCE = 1e-3
# A measurement crops the box when the peak has grown this much since the last crop.
CONCENTRATED = 2.0


def _gaussian(values, centre, sigma):
    """Unnormalised Gaussian weights, peak 1 at the value nearest `centre` even for sigma -> 0."""
    d2 = (np.asarray(values) - centre) ** 2
    return np.exp(-(d2 - d2.min()) / (2.0 * max(sigma, 1e-9) ** 2))


def _support(values, cut):
    """(first, last + 1) index of the values >= cut."""
    above = np.flatnonzero(values >= cut)
    return int(above[0]), int(above[-1]) + 1


class GridFilter(Localizer):
    """The filter over `grid` (the reported grid) with the tag map `tags` (id -> (x, y, z)
    world)."""

    def __init__(self, grid, tags, initial_pose='known', start=START, initial_sigma_xy=0.05,
                 initial_sigma_theta=math.radians(5.0), translation_noise=0.05,
                 rotation_noise=math.radians(5.0), noise_distance=0.1,
                 noise_angle=math.radians(10.0), drift_noise=math.radians(1.0),
                 translation_step=0.06, rotation_step=math.radians(7.0), range_noise=0.05,
                 bearing_noise=math.radians(5.0), outlier_probability=1e-3, belief_floor=1e-6,
                 estimate='mean', estimate_window=0.2, margin=1.0, active_threshold=1e-6,
                 active_margin=0.2, dtype=np.float32, warn=None):
        if initial_pose not in ('known', 'unknown'):
            raise ValueError('initial_pose must be known or unknown, got %r' % (initial_pose,))
        if not 0.0 <= belief_floor < 1.0:
            raise ValueError('belief_floor must be in [0, 1), got %r' % (belief_floor,))
        for name, value in (('margin', margin), ('active_margin', active_margin),
                            ('estimate_window', estimate_window)):
            if not (math.isfinite(value) and value >= 0):
                raise ValueError('%s must be a finite number >= 0, got %r' % (name, value))
        if not 0.0 <= active_threshold < 1.0:
            raise ValueError('active_threshold must be in [0, 1), got %r' % (active_threshold,))
        Localizer.__init__(self, grid, tags, start, translation_step, rotation_step, warn)
        # Whole cells of margin; the reported grid starts at cell (pad, pad) of `states`.
        self.pad = int(math.ceil(margin / grid.cell - 1e-9))
        self.states = grid.padded(self.pad)
        self.initial_pose = initial_pose
        self.estimate_mode = estimate
        self.floor = belief_floor
        self.threshold = active_threshold
        self.crop_cells = int(math.ceil(active_margin / grid.cell - 1e-9))
        self.window_cells = max(int(math.ceil(estimate_window / grid.cell - 1e-9)), 1)
        self.motion = MotionModel(self.states, translation_noise, rotation_noise, noise_distance,
                                  noise_angle, drift_noise)
        self.measurement_model = MeasurementModel(self.states, self.tags, range_noise,
                                                  bearing_noise, outlier_probability, dtype=dtype)
        self.state = self._prior(initial_sigma_xy, initial_sigma_theta, dtype)
        self.counts.update(dense_updates=0, left_grid=0)
        # The box's size after each step and the most it held, for the benchmark.
        self.largest_box = self.state.excess.size
        self._boxes = [0, 0]
        self._cropped_peak = float(self.state.excess.max())

    def _prior(self, sigma_xy, sigma_theta, dtype):
        if self.initial_pose == 'unknown':
            return self._uniform(dtype)
        s = self.states
        sx, sy, st = self.start
        px, py = _gaussian(s.xs, sx, sigma_xy), _gaussian(s.ys, sy, sigma_xy)
        # Built over the cells where the Gaussian is not negligible (all of them when dense).
        if self.threshold > 0:
            (i0, i1), (j0, j1) = (_support(p, TINY) for p in (px, py))
        else:
            i0, i1, j0, j1 = 0, s.nx, 0, s.ny
        prior = px[i0:i1, None] * py[None, j0:j1]
        prior[prior < TINY] = 0.0
        # The whole heading Gaussian in one bin, bin 0 centred on the start heading.
        excess = (prior / prior.sum()).astype(dtype)[:, :, None]
        belief = Belief(s, excess, (i0, j0), 0, sigma_theta ** 2, heading_offset=st)
        belief.floor_variance = s.bin_width ** 2 / 12.0
        if self.threshold > 0:
            belief.crop(self.threshold, self.crop_cells)
        else:
            belief.expand()
        return belief

    def _uniform(self, dtype=None):
        """Uniform over the reported area and every heading (global mode's prior: the robot
        starts in the area): each bin's heading uniform within it."""
        g = self.grid
        dtype = dtype or self.state.excess.dtype
        belief = Belief(self.states, np.full(g.shape, 1.0 / g.size, dtype=dtype),
                        (self.pad, self.pad), 0, g.bin_width ** 2 / 12.0)
        if not self.threshold > 0:
            belief.expand()
        return belief

    @property
    def estimate_mode(self):
        """`mean` or `cell` (see the module docstring); setting it drops the cached estimate."""
        return self._estimate_mode

    @estimate_mode.setter
    def estimate_mode(self, mode):
        if mode not in ESTIMATES:
            raise ValueError('estimate must be one of %s, got %r' % ('/'.join(ESTIMATES), mode))
        self._estimate_mode = mode
        self._local = None

    @property
    def belief(self):
        """The whole belief over `states` as one dense array (costs the whole grid: for tests
        and inspection, not for every step)."""
        return self.state.dense()

    def _move(self, dx, dy, dtheta, distance):
        # Turning is applied with every flush, even a small one: the heading's spread then grows
        # while driving too, so measurements can pull a drifting heading back (docs).
        if distance:
            self.motion.translate(self.state, dx, dy)
        self.motion.rotate(self.state, dtheta, distance)
        self.state.rebin()
        if not self.state.normalise():
            self.counts['left_grid'] += 1
            self.warn('the whole belief drove off the grid (margin included); starting again '
                      'from a uniform belief over the area')
            self.state = self._uniform()
        self._settle()

    def _settle(self, measured=False):
        """Crop the box to the belief's support: after a move (which grew it), and after a
        measurement once the peak has at least doubled since the last crop (the belief has
        concentrated: global mode's first arrays); other measurements leave the box to the next
        move, which saves the crop's scans of the box."""
        peak = float(self.state.excess.max())
        if not measured or peak > CONCENTRATED * self._cropped_peak:
            self.largest_box = max(self.largest_box, self.state.excess.size)
            self.state.crop(self.threshold, self.crop_cells)
            self._cropped_peak = peak
        self._boxes[0] += self.state.excess.size
        self._boxes[1] += 1

    @property
    def box_mean(self):
        """Mean number of states in the box after a step (the work a step does)."""
        return self._boxes[0] / max(self._boxes[1], 1)

    def _posterior(self, seen):
        """(unnormalised posterior over the box, its sum, the box's heading mu and tau^2 after
        the detections)."""
        b = self.state
        likelihood, mu, var = self.measurement_model.update(seen, b.window, b.thetas, b.mu,
                                                            b.var)[:3]
        posterior = likelihood * b.probability()
        return posterior, float(posterior.sum(dtype=np.float64)), mu, var

    def _outside_is_negligible(self, seen, total):
        """True when the states outside the box (the floor alone) cannot hold more than
        SPARSE_TOLERANCE of the posterior: first by the crude bound floor x their number, else
        by the measurement's own bound of its likelihood summed over the grid."""
        b = self.state
        limit = SPARSE_TOLERANCE * total
        return (b.floor * b.outside <= limit or b.floor * self.measurement_model.floor_bound(
            seen, b.floor_variance) <= limit)

    def _update(self, stamp, seen):
        b = self.state
        posterior, total, mu, var = self._posterior(seen)
        tiny = np.finfo(posterior.dtype).tiny
        expanded = not b.full and not (total > tiny and self._outside_is_negligible(seen, total))
        if expanded:
            b.expand()
            posterior, total, mu, var = self._posterior(seen)
            self.counts['dense_updates'] += 1
        # Below the smallest normal number 1 / total overflows the dtype (inf, then NaN belief).
        if not (math.isfinite(total) and total > tiny):
            self._collapsed(stamp, seen, total)
            self._settle()
            return False
        self.log_likelihood += (math.log(total)
                                - len(seen) * self.measurement_model.log_normaliser())
        posterior *= posterior.dtype.type((1.0 - self.floor) / total)
        b.floor = self.floor / self.states.size
        b.fields = np.stack([posterior, mu, var])
        b.rebin()
        self._settle(measured=not expanded)
        return True

    def _belief_estimate(self):
        """(pose of the most likely state, the estimate at the anchor, its probability)."""
        b, s = self.state, self.states
        (i, j, k), probability = b.argmax()
        p, headings, (i0, i1), (j0, j1) = b.around(i, j, k, self.window_cells)
        # The most likely state at its mean heading; the window's centre is that state.
        centre = (float(s.xs[i]), float(s.ys[j]), float(headings[i - i0, j - j0, 1]))
        if self.estimate_mode == 'cell':
            return centre, centre, probability
        # Probability-weighted mean pose of the window's states.
        total = float(p.sum())
        x = float(np.dot(p.sum(axis=(1, 2)), s.xs[i0:i1])) / total
        y = float(np.dot(p.sum(axis=(0, 2)), s.ys[j0:j1])) / total
        theta = math.atan2(float((p * np.sin(headings)).sum()), float((p * np.cos(headings)).sum()))
        return centre, (x, y, theta), probability

    def belief_xy(self):
        """The belief summed over heading on the reported grid, shape (grid.nx, grid.ny)."""
        return self.state.xy(self.pad, self.pad, self.grid.nx, self.grid.ny)
