"""The grid filter's belief: a probability per (x, y, heading-bin) state, kept where it matters.

    P(state) = floor + excess(state)

`floor` is one scalar for every state of the grid; `excess` is non-zero only inside the box, a
dense (bx, by, bk) array over the cells [i0, i0 + bx) x [j0, j0 + by) of the grid and the heading
bins k0, k0 + 1, ... (bk of them, modulo the grid's nk). The filter's steps work on the box alone,
so their cost grows with the belief's support, not with the grid. A box covering the whole grid
is the dense filter: the same code, the same numbers.

Heading within a bin: each state's heading is a Gaussian N(centre of its bin + mu, tau^2) (`mu`
and `var` = tau^2, box arrays, rad and rad^2), with |mu| kept within REBIN bins: rebin() moves a
state whose mean has left its bin to the neighbouring bin. So the assignment's 10-degree bins index a
heading resolved far more finely, and a turn moves every state exactly: bin k is centred at
k x bin_width + `heading_offset`, and the offset follows the odometry's turns. States outside
the box hold the floor with mu = 0 and tau^2 = `floor_variance`.

After each step the box is cropped to the states whose excess is at least `threshold` times the
largest, plus `margin` cells (at least one, so the 3 x 3 x 3 estimate window around the most
likely state lies inside the box); what lay below the threshold outside the new box falls back
to the floor (at most threshold x peak per state).
"""
import math

import numpy as np

# A state is moved to the next bin once its mean heading is this many bins from its bin's
# centre: beyond half a bin, so that a heading near a bin edge is not moved to and fro.
REBIN = 0.75
# crop() reallocates the box only when that leaves out at least this share of its states.
CROP_SAVING = 0.2
# rebin() moves only states holding at least this share of the most likely state's
# probability: a state's heading is its own (bin centre + mu) wherever it is filed, the bin only
# says which histogram cell counts it, and moving states every step would cost more than the
# step.
REBIN_SHARE = 1e-3



class Belief(object):
    """floor + excess over `grid` (lab4.localization.grid.Grid): the box at cell `origin`
    (i0, j0) and bin k0, every state of it with heading offset 0 and variance `variance`."""

    def __init__(self, grid, excess, origin=(0, 0), k0=0, variance=0.0, heading_offset=0.0):
        self.grid = grid
        # excess, mu and var stacked: one array op moves all three.
        self.fields = np.stack([excess, np.zeros_like(excess), np.full_like(excess, variance)])
        self.i0, self.j0 = (int(v) for v in origin)
        self.k0 = int(k0) % grid.nk
        self.floor = 0.0
        self.floor_variance = float(variance)
        self.heading_offset = float(heading_offset)

    @property
    def excess(self):
        return self.fields[0]

    @property
    def mu(self):
        return self.fields[1]

    @property
    def var(self):
        return self.fields[2]

    @property
    def window(self):
        """(i0, i1, j0, j1): the box's cells along x and y, [i0, i1) x [j0, j1)."""
        bx, by, _ = self.excess.shape
        return self.i0, self.i0 + bx, self.j0, self.j0 + by

    @property
    def bins(self):
        """The grid heading bin of each of the box's bins."""
        return (self.k0 + np.arange(self.excess.shape[2])) % self.grid.nk

    @property
    def full(self):
        """True when the box is the whole grid (the dense filter)."""
        return self.excess.shape == self.grid.shape

    @property
    def outside(self):
        """Number of states outside the box."""
        return self.grid.size - self.excess.size

    @property
    def thetas(self):
        """Centre heading of each of the box's bins (radians)."""
        return (self.k0 + np.arange(self.excess.shape[2])) * self.grid.bin_width + \
            self.heading_offset

    def probability(self):
        """P over the box."""
        return self.excess + self.excess.dtype.type(self.floor) if self.floor else self.excess

    def total(self):
        return float(self.excess.sum(dtype=np.float64)) + self.floor * self.grid.size

    def normalise(self):
        """Scale to a total of 1 (motion drops what leaves the grid); False (and unchanged)
        when nothing is left."""
        total = self.total()
        if not total > 0:
            return False
        self.fields[0] *= self.fields.dtype.type(1.0 / total)
        self.floor /= total
        return True

    def turn(self, angle, variance):
        """Turn every state by `angle` (exactly: the bins' offset) and add `variance` to each
        state's heading variance."""
        self.heading_offset = (self.heading_offset + angle) % (2.0 * math.pi)
        self.fields[2] += self.fields.dtype.type(variance)
        self.floor_variance += variance

    def _resize(self, spans):
        """Take the box to the cell and bin ranges spans = ((a0, a1), (b0, b1), (c0, c1)),
        relative to the box (they may reach beyond it: padding there)."""
        shape = self.excess.shape
        if all((lo, hi) == (0, n) for (lo, hi), n in zip(spans, shape)):
            return
        inner = tuple(slice(max(lo, 0), min(hi, n)) for (lo, hi), n in zip(spans, shape))
        where = tuple(slice(s.start - lo, s.stop - lo) for s, (lo, _) in zip(inner, spans))
        new = np.empty((3,) + tuple(hi - lo for lo, hi in spans), dtype=self.fields.dtype)
        if new[0].shape != self.excess[inner].shape:
            new[0], new[1], new[2] = 0.0, 0.0, self.floor_variance
        new[(slice(None),) + where] = self.fields[(slice(None),) + inner]
        self.fields = new
        self.i0 += spans[0][0]
        self.j0 += spans[1][0]
        self.k0 = (self.k0 + spans[2][0]) % self.grid.nk

    def pad(self, cells_x, cells_y, bins=0):
        """Grow the box by that many cells on each side (within the grid) and heading bins on
        each side (at most all of them), excess 0 there."""
        i0, i1, j0, j1 = self.window
        g = self.grid
        bk = self.excess.shape[2]
        grow = min(bins, (g.nk - bk) // 2)
        extra = g.nk - bk - 2 * grow if bins > grow else 0
        self._resize(((max(i0 - cells_x, 0) - i0, min(i1 + cells_x, g.nx) - i0),
                      (max(j0 - cells_y, 0) - j0, min(j1 + cells_y, g.ny) - j0),
                      (-grow, bk + grow + extra)))

    def expand(self):
        """The box becomes the whole grid."""
        self.pad(self.grid.nx, self.grid.ny, self.grid.nk)

    def crop(self, threshold, margin=1):
        """Shrink the box to the states holding excess >= threshold x the largest, plus `margin`
        cells (at least 1); threshold 0 keeps the box as it is (the dense filter)."""
        if not threshold > 0:
            return
        e = self.excess
        cut = e.dtype.type(threshold * float(e.max()))
        if not cut > 0:
            return
        margin = max(int(margin), 1)
        top = e.max(axis=2)
        spans = []
        for axis in (0, 1):
            above = np.flatnonzero(top.max(axis=1 - axis) >= cut)
            spans.append((max(int(above[0]) - margin, 0),
                          min(int(above[-1]) + 1 + margin, e.shape[axis])))
        start, end = _bin_span(e.max(axis=(0, 1)) >= cut, e.shape[2] == self.grid.nk)
        kept = (spans[0][1] - spans[0][0]) * (spans[1][1] - spans[1][0]) * (end - start)
        if kept > (1.0 - CROP_SAVING) * e.size:
            return
        if end > e.shape[2]:
            # The run wraps past the last bin: turn the box so that it starts at bin 0.
            self.fields = np.roll(self.fields, -start, axis=3)
            self.k0 = (self.k0 + start) % self.grid.nk
            start, end = 0, end - start
        self._resize(spans + [(start, end)])

    def rebin(self):
        """Move each state (of REBIN_SHARE of the peak or more) whose mean heading is more than
        REBIN bins from its bin's centre to the neighbouring bin, merging it there
        (probabilities add, headings moment-matched). Few states move at a time: they are
        moved one by one, not the whole box."""
        half = self.mu.dtype.type(REBIN * self.grid.bin_width)
        far = np.abs(self.mu) > half
        if not far.any():
            return
        far &= self.excess >= self.excess.dtype.type(REBIN_SHARE * float(self.excess.max()))
        ii, jj, kk = np.nonzero(far)
        if not len(ii):
            return
        bk = self.excess.shape[2]
        if bk < self.grid.nk and (kk.min() == 0 or kk.max() == bk - 1):
            before = self.k0
            self.pad(0, 0, 1)
            kk = (kk + (before - self.k0)) % self.grid.nk
            bk = self.excess.shape[2]
        e, mu, var = self.fields
        step = np.where(mu[ii, jj, kk] > 0, 1, -1)
        source = (ii, jj, kk)
        target = (ii, jj, (kk + step) % bk)
        moved = e[source]
        offset = mu[source] - step * self.grid.bin_width
        second = moved * (var[source] + offset * offset)
        # The floor stays behind where a state moved away.
        e[source], mu[source], var[source] = 0.0, 0.0, self.floor_variance
        flat = np.ravel_multi_index(target, e.shape)
        cells, which = np.unique(flat, return_inverse=True)
        add = [np.bincount(which, weights=w) for w in (moved, moved * offset, second)]
        e, mu, var = (a.reshape(-1) for a in self.fields)
        held = e[cells] + self.floor
        mass = held + add[0]
        mean = (held * mu[cells] + add[1]) / mass
        spread = (held * (var[cells] + mu[cells] ** 2) + add[2]) / mass - mean * mean
        e[cells] = mass - self.floor
        mu[cells] = mean
        var[cells] = np.maximum(spread, 0.0)

    def argmax(self):
        """(i, j, k) of the most likely state (grid indices) and its probability."""
        flat = int(self.excess.argmax())
        i, j, m = np.unravel_index(flat, self.excess.shape)
        return ((int(i) + self.i0, int(j) + self.j0, (int(m) + self.k0) % self.grid.nk),
                float(self.excess.flat[flat]) + self.floor)

    def around(self, i, j, k, cells=1):
        """The states within `cells` cells and one bin of (i, j, k) (which is in the box):
        (probabilities (a, b, 3), their mean headings (a, b, 3) in rad, (i0, i1), (j0, j1)).
        Cells outside the box hold the floor alone and are left out; bins outside it are given
        the floor."""
        b0, b1, c0, c1 = self.window
        i0, i1 = max(i - cells, b0), min(i + cells + 1, b1)
        j0, j1 = max(j - cells, c0), min(j + cells + 1, c1)
        part = (slice(i0 - b0, i1 - b0), slice(j0 - c0, j1 - c0))
        nk, bk = self.grid.nk, self.excess.shape[2]
        m = (k - self.k0) % nk
        theta = np.arange(k - 1, k + 2) * self.grid.bin_width + self.heading_offset
        if 1 <= m <= bk - 2:
            p = self.excess[part + (slice(m - 1, m + 2),)] + self.floor
            return p, theta + self.mu[part + (slice(m - 1, m + 2),)], (i0, i1), (j0, j1)
        local = (np.arange(k - 1, k + 2) - self.k0) % nk
        inside = local < bk
        index = np.where(inside, local, 0)
        p = np.where(inside, self.excess[part][:, :, index], 0.0) + self.floor
        mu = np.where(inside, self.mu[part][:, :, index], 0.0)
        return p, theta + mu, (i0, i1), (j0, j1)

    def xy(self, i0, j0, nx, ny):
        """The belief summed over heading on the nx x ny cells from grid cell (i0, j0)."""
        out = np.full((nx, ny), self.floor * self.grid.nk)
        b0, b1, c0, c1 = self.window
        x0, x1 = max(b0, i0), min(b1, i0 + nx)
        y0, y1 = max(c0, j0), min(c1, j0 + ny)
        if x0 < x1 and y0 < y1:
            # einsum's summing loop is several times faster than sum(axis=2) on the last axis.
            out[x0 - i0:x1 - i0, y0 - j0:y1 - j0] += np.einsum(
                'ijk->ij', self.excess[x0 - b0:x1 - b0, y0 - c0:y1 - c0])
        return out

    def dense(self):
        """The whole belief as one array of grid.shape (for tests and inspection: it costs the
        whole grid)."""
        out = np.full(self.grid.shape, self.floor, dtype=self.excess.dtype)
        i0, i1, j0, j1 = self.window
        out[i0:i1, j0:j1][:, :, self.bins] += self.excess
        return out


def _bin_span(occupied, circle):
    """(first, last + 1) of the box's occupied heading bins; on a full circle of bins, the
    shortest run covering them, whose end lies beyond the last bin when it wraps."""
    above = np.flatnonzero(occupied)
    n = len(occupied)
    if not circle:
        return int(above[0]), int(above[-1]) + 1
    if len(above) == n:
        return 0, n
    # The run leaves out the longest gap between occupied bins around the circle.
    gaps = np.diff(np.append(above, above[0] + n))
    widest = int(np.argmax(gaps))
    start = int(above[(widest + 1) % len(above)])
    end = int(above[widest]) + 1
    return start, end if end > start else end + n


def from_moments(moments, floor, floor_variance):
    """Stacked (excess, mu, var) from stacked (probability, first and second heading moments)
    of each state, its floor included; a state without probability gets mu 0 and
    floor_variance."""
    mass, first, second = moments
    held = mass > 0
    mu = np.divide(first, mass, out=np.zeros_like(mass), where=held)
    var = np.divide(second, mass, out=np.full_like(mass, floor_variance), where=held) - mu * mu
    np.maximum(var, 0.0, out=var)
    if floor:
        mass -= mass.dtype.type(floor)
    return np.stack([mass, mu, var])
