"""Discrete Bayes filter over the cells of a maze: motion prediction and measurement update.

The compass gives the heading outright, so the state is the cell alone. A move "one cell towards
direction d", reported done by the navigator, took the robot to the neighbour towards d with
probability p_move; otherwise (1 - p_move) it is still where it was. A cell with a wall, a landmark
in the way or the arena edge towards d allows only the second: its mass is weighed by 1 - p_move,
the chance of a report of a move that did not happen, and the belief normalised again. (Keeping all
of a walled cell's mass instead would let a hypothesis the move contradicts outgrow the true one
wherever the readings cannot tell them apart, as along a corridor.) Measurements are likelihood
vectors over the cells (the wall model, landmark distances, ...), multiplied in.
"""
import numpy as np

from lab4.maze.world import DIRECTION_VECTORS, DIRECTIONS


def move_targets(world):
    """{direction: (n_cells,) 0-based index each cell's mass lands on after a successful move}:
    the neighbour where the world's move_table allows the move (no wall, no landmark in the way),
    else the cell itself."""
    index = np.arange(world.n_cells)
    row, col = np.divmod(index, world.cols)
    targets = {}
    for k, d in enumerate(DIRECTIONS):
        dx, dy = DIRECTION_VECTORS[d]
        targets[d] = np.where(world.move_table[:, k], (row - dy) * world.cols + col + dx, index)
    return targets


def best_cells(probabilities, rtol=1e-9):
    """1-based cells tied for the maximum (within a relative tolerance, for float round-off)."""
    p = np.asarray(probabilities, dtype=float)
    return [int(c) + 1 for c in np.flatnonzero(p >= p.max() * (1.0 - rtol))]


def entropy_bits(probabilities):
    """Shannon entropy of a distribution over the cells, in bits (0 = certain)."""
    p = np.asarray(probabilities, dtype=float)
    p = p[p > 0]
    return float(-(p * np.log2(p)).sum())


class CellFilter(object):
    """Belief over the cells of `world`; uniform at the start (the start is unknown)."""

    def __init__(self, world, p_move=0.99):
        if not 0.0 <= p_move <= 1.0:
            raise ValueError('p_move must be in [0, 1], got %r' % (p_move,))
        self.n_cells = world.n_cells
        self.p_move = float(p_move)
        self._targets = move_targets(world)
        self._movable = {d: t != np.arange(self.n_cells) for d, t in self._targets.items()}
        self.belief = np.full(self.n_cells, 1.0 / self.n_cells)

    def predict(self, direction):
        """Motion step for one move towards `direction` ('W', 'N', 'E' or 'S') reported done.
        Should every cell with mass have a wall that way (only possible with p_move = 1), the
        robot stayed: the belief is kept."""
        movable = self._movable[direction]
        moved = np.bincount(self._targets[direction], weights=np.where(movable, self.belief, 0.0),
                            minlength=self.n_cells)
        belief = (1.0 - self.p_move) * self.belief + self.p_move * moved
        total = belief.sum()
        if total > 0.0:
            self.belief = belief / total
        return self.belief

    def update(self, likelihood):
        """Measurement step: belief times P(z | cell), normalised.

        A measurement that contradicts every cell the belief allows (total mass zero, only possible
        with likelihoods that reach 0) restarts from that measurement alone instead of dividing by 0.
        """
        like = np.asarray(likelihood, dtype=float)
        posterior = self.belief * like
        total = posterior.sum()
        if not total > 0.0:
            posterior, total = like.copy(), like.sum()
            if not total > 0.0:
                return self.belief
        self.belief = posterior / total
        return self.belief

    def best_cells(self):
        return best_cells(self.belief)

    def peak(self):
        return float(self.belief.max())

    def entropy(self):
        return entropy_bits(self.belief)
