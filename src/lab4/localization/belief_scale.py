"""The belief over x, y on a log scale, as the displays show it (rviz heat map, bag video).

A linear scale would show only the peak; the log scale keeps the spread of a belief visible.
"""
import numpy as np


def log_levels(belief_xy, decades):
    """Levels in 0..1 of each cell: 1 for the most likely cell, falling linearly per power of ten
    below it to 0 at `decades` powers below (and for anything less, zeros included). An all-zero
    belief is all 0."""
    belief = np.asarray(belief_xy, dtype=float)
    top = belief.max()
    if not top > 0:
        return np.zeros(belief.shape)
    with np.errstate(divide='ignore'):
        level = 1.0 + np.log10(belief / top) / decades
    return np.clip(level, 0.0, 1.0)
