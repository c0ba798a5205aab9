"""Motion step of the grid filter: move every state by an odometry change, with Gaussian noise.

The odometry change (dx, dy) is in the robot frame, so the belief of heading bin k moves by
R(theta_k) (dx, dy) in the world, then every heading turns by dtheta. Each axis is moved by a
3-tap kernel whose mean is the (fractional) shift and whose variance is the motion noise: the
taps are set by moment matching, so sub-cell motion is kept exactly on average and the total
probability is preserved. A motion too large for one 3-tap pass is split into equal passes.
Turning is the same kernel for every cell, so it is applied as one (nk x nk) circulant matrix.

A 3-tap kernel cannot be narrower than linear interpolation, whose variance is f (1 - f) for a
fractional shift f; that resampling spread stands in for the noise when it is the larger.

Border: the grid edge is treated as a wall. Belief pushed past an x or y edge stays in the edge
cell, so no probability leaves the grid (heading wraps around).

Noise: translation_noise (m) is the standard deviation added per noise_distance driven,
rotation_noise (rad) per noise_angle turned and drift_noise (rad) of heading per noise_distance
driven; variances grow linearly with the motion (a random walk), so the spread per metre does not
depend on how the motion is chunked into steps.
"""
import math

import numpy as np


def tap_weights(shift, variance):
    """(w_minus, w_zero, w_plus) of the 3-tap kernel with mean `shift` and variance `variance`
    (cells, cells^2; shift may be an array, |shift| <= 1), the variance kept between the
    interpolation minimum |s| (1 - |s|) and the largest 3 taps can hold, 1 - s^2."""
    shift = np.asarray(shift, dtype=float)
    a = np.abs(shift)
    variance = np.clip(variance, a * (1.0 - a), 1.0 - a * a)
    second = variance + shift * shift
    return (second - shift) / 2.0, 1.0 - second, (second + shift) / 2.0


def passes_needed(shift, variance):
    """Fewest equal passes whose 3-tap kernels carry `shift` (cells, max over headings) and
    `variance` (cells^2) in full and stay single-peaked: per pass, with s = shift/n and
    v = variance/n, s^2 + v <= 1 (weights >= 0) and <= (2 + |s|)/3 (centre weight not below
    the smaller side weight)."""
    n = 1
    while (shift / n) ** 2 + variance / n > min(1.0, (2.0 + abs(shift / n)) / 3.0):
        n += 1
    return n


class MotionModel(object):
    """Applies odometry changes to beliefs of shape grid.shape (C-contiguous float arrays):
    a change (dx, dy, dtheta) is translate(dx, dy), then rotate(dtheta)."""

    def __init__(self, grid, translation_noise=0.05, rotation_noise=math.radians(5.0),
                 noise_distance=0.1, noise_angle=math.radians(10.0),
                 drift_noise=math.radians(1.0)):
        for name, value in (('translation_noise', translation_noise),
                            ('rotation_noise', rotation_noise), ('drift_noise', drift_noise)):
            if not (math.isfinite(value) and value >= 0):
                raise ValueError('%s must be a finite number >= 0, got %r' % (name, value))
        for name, value in (('noise_distance', noise_distance), ('noise_angle', noise_angle)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError('%s must be a finite number > 0, got %r' % (name, value))
        self.grid = grid
        self.translation_noise = translation_noise
        self.rotation_noise = rotation_noise
        self.noise_distance = noise_distance
        self.noise_angle = noise_angle
        self.drift_noise = drift_noise
        self.cos = np.cos(grid.thetas)
        self.sin = np.sin(grid.thetas)
        # circulant[k, k'] = kernel[k' - k]: the mass of bin k that lands in bin k'.
        self._offsets = (np.arange(grid.nk)[None, :] - np.arange(grid.nk)[:, None]) % grid.nk
        self._spare = None
        self._tmp = None

    def translation_variance(self, distance):
        """Noise variance (m^2, per axis) for driving `distance` metres."""
        return self.translation_noise ** 2 * abs(distance) / self.noise_distance

    def rotation_variance(self, angle, distance=0.0):
        """Heading noise variance (rad^2) for turning by `angle` radians while driving
        `distance` metres."""
        return (self.rotation_noise ** 2 * abs(angle) / self.noise_angle
                + self.drift_noise ** 2 * abs(distance) / self.noise_distance)

    def translate(self, belief, dx, dy):
        """Belief after driving (dx, dy) metres in the robot frame.

        The returned array may reuse the memory of `belief` (no allocation per step): use the
        result, not the argument, afterwards. The same holds for rotate(). The model keeps its
        own scratch arrays and only ever swaps `belief` with them, so a caller's other buffers
        (GridFilter's likelihood) are never written: belief, likelihood and this model's spare
        are three separate arrays."""
        g = self.grid
        # World displacement of each heading bin, in cells.
        sx = (self.cos * dx - self.sin * dy) / g.cell
        sy = (self.sin * dx + self.cos * dy) / g.cell
        variance = self.translation_variance(math.hypot(dx, dy)) / g.cell ** 2
        n = passes_needed(max(np.abs(sx).max(), np.abs(sy).max()), variance)
        for _ in range(n):
            belief = self._pass(belief, 0, tap_weights(sx / n, variance / n))
            belief = self._pass(belief, 1, tap_weights(sy / n, variance / n))
        return belief

    def rotate(self, belief, dtheta, distance=0.0):
        """Belief after turning by dtheta radians (see translate)."""
        g = self.grid
        shift = dtheta / g.bin_width
        variance = self.rotation_variance(dtheta, distance) / g.bin_width ** 2
        n = passes_needed(abs(shift), variance)
        w_minus, w_zero, w_plus = tap_weights(shift / n, variance / n)
        kernel = np.zeros(g.nk)
        kernel[0] = 1.0
        for _ in range(n):
            kernel = w_zero * kernel + w_plus * np.roll(kernel, 1) + w_minus * np.roll(kernel, -1)
        circulant = kernel[self._offsets].astype(belief.dtype)
        out, _ = self._buffers(belief)
        np.matmul(belief.reshape(-1, g.nk), circulant, out=out.reshape(-1, g.nk))
        self._spare = belief
        return out

    def _buffers(self, belief):
        if (self._spare is None or self._spare.shape != belief.shape
                or self._spare.dtype != belief.dtype or self._spare is belief):
            self._spare = np.empty_like(belief)
            self._tmp = np.empty_like(belief)
        return self._spare, self._tmp

    def _pass(self, a, axis, weights):
        """One 3-tap pass along x (axis 0) or y (axis 1) with per-heading weights:
        out[n] = w0 a[n] + w+ a[n-1] + w- a[n+1], the edge cells keeping what would leave.

        Works on flat views so every operation runs over long contiguous memory: along x a
        neighbour is ny*nk elements away, along y nk elements; the y shift crosses from the last
        y of one x row into the first of the next, which the row fix-up below undoes."""
        g = self.grid
        nx, ny, nk = g.shape
        w_minus, w_zero, w_plus = (np.tile(np.asarray(w, dtype=a.dtype), ny) for w in weights)
        out, tmp = self._buffers(a)
        step = ny * nk if axis == 0 else nk
        a2, out2, tmp2 = (v.reshape(nx, ny * nk) for v in (a, out, tmp))
        flat_out, flat_tmp = out.reshape(-1), tmp.reshape(-1)
        np.multiply(a2, w_zero, out=out2)
        for w, sign in ((w_plus, 1), (w_minus, -1)):
            np.multiply(a2, w, out=tmp2)
            if sign > 0:
                flat_out[step:] += flat_tmp[:-step]
            else:
                flat_out[:-step] += flat_tmp[step:]
            edge = -1 if sign > 0 else 0
            if axis == 0:
                out[edge] += tmp[edge]
            else:
                out[:, edge] += tmp[:, edge]
                # Undo the shift across x rows: y = ny-1 of row i is not next to y = 0 of i+1.
                if sign > 0:
                    out[1:, 0] -= tmp[:-1, -1]
                else:
                    out[:-1, -1] -= tmp[1:, 0]
        self._spare = a
        return out
