"""The Task 1 landmark measurement model: a normal density per landmark, multiplied over landmarks.

For cell c and landmark j, s[c, j] is the distance from the cell centre to the landmark's centre
(precomputed from the map); mu[j] is the distance the robot measured. The likelihood of a cell is
W[c] = prod_j N(s[c, j]; mu[j], sigma) over the landmarks seen, and the probabilities are W
normalised over the cells. With one sigma for every landmark the best cell is the one whose
distances are closest to the measured ones in the least-squares sense, whatever sigma is; sigma
only sets how peaked the printed probabilities are (the lab uses 1).
"""
import math

import numpy as np

DEFAULT_SIGMA = 1.0


def calculate_normdist(s, mu, sigma):
    """Normal density at s of N(mu, sigma^2), as scipy.stats.norm.pdf(s, mu, sigma); vectorised."""
    z = (np.asarray(s, dtype=float) - mu) / sigma
    return np.exp(-0.5 * z * z) / (sigma * math.sqrt(2.0 * math.pi))


def cell_landmark_distances(world):
    """(n_cells, n_landmarks) distance from every cell centre to every landmark centre."""
    centers = world.cell_centers()
    marks = np.array([(l.x, l.y) for l in world.landmarks], dtype=float).reshape(-1, 2)
    return np.linalg.norm(centers[:, np.newaxis, :] - marks[np.newaxis, :, :], axis=2)


def cell_likelihood(distances, measured, sigma=DEFAULT_SIGMA):
    """W per cell: product over the landmarks with a finite entry in `measured` (length
    n_landmarks, NaN where a landmark was not seen) of N(s; mu, sigma). All ones if none was seen."""
    measured = np.asarray(measured, dtype=float)
    seen = np.isfinite(measured)
    return calculate_normdist(distances[:, seen], measured[np.newaxis, seen], sigma).prod(axis=1)


def normalise(weights):
    """Probabilities from non-negative weights (uniform when they are all zero)."""
    weights = np.asarray(weights, dtype=float)
    total = weights.sum()
    if not total > 0.0:
        return np.full(weights.shape, 1.0 / weights.size)
    return weights / total


def cell_probabilities(distances, measured, sigma=DEFAULT_SIGMA):
    """P(cell | measured distances) with a uniform prior: normalised W."""
    return normalise(cell_likelihood(distances, measured, sigma))

