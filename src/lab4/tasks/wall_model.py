"""The Task 2 wall sensor model: P(z | cell) for every cell from the world's WNES wall table.

Each direction is read independently, so the likelihood of an observation is the product over W, N,
E and S of P(z_d | wall_d): 0.8 to see a wall that is there, 0.6 to see an opening that is there
(the course's numbers; the complements 0.2 and 0.4 are the two kinds of error).
"""
import numpy as np

from lab4.tasks.landmark_model import normalise


class WallSensorModel(object):
    """P(z = wall | wall) = p_wall_given_wall, P(z = no wall | no wall) = p_open_given_open."""

    def __init__(self, p_wall_given_wall=0.8, p_open_given_open=0.6):
        for name, p in (('p_wall_given_wall', p_wall_given_wall), ('p_open_given_open', p_open_given_open)):
            if not 0.0 < p < 1.0:
                raise ValueError('%s must be strictly between 0 and 1, got %r' % (name, p))
        self.p_wall_given_wall = float(p_wall_given_wall)
        self.p_open_given_open = float(p_open_given_open)

    def likelihood(self, wall_table, observed):
        """(n_cells,) P(z | cell): product over the four directions; observed is (4,) bool WNES."""
        table = np.asarray(wall_table, dtype=bool)
        z = np.asarray(observed, dtype=bool)[np.newaxis, :]
        per_direction = np.where(table,
                                 np.where(z, self.p_wall_given_wall, 1.0 - self.p_wall_given_wall),
                                 np.where(z, 1.0 - self.p_open_given_open, self.p_open_given_open))
        return per_direction.prod(axis=1)

    def measurement_probabilities(self, wall_table, observed):
        """P(cell | z) from this measurement alone (uniform prior): the normalised likelihood."""
        return normalise(self.likelihood(wall_table, observed))

