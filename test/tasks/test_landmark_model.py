import numpy as np
import pytest
from scipy.stats import norm

from lab4.maze.world import load_world
from lab4.tasks.landmark_model import (calculate_normdist, cell_landmark_distances, cell_likelihood,
                                       cell_probabilities, normalise)


@pytest.fixture(scope='module')
def task1():
    return load_world('task1')


def test_normdist_matches_scipy():
    s = np.linspace(-3.0, 9.0, 101)
    for mu, sigma in ((2.915, 1.0), (0.0, 0.3), (4.0, 2.5)):
        np.testing.assert_allclose(calculate_normdist(s, mu, sigma), norm.pdf(s, mu, sigma), rtol=1e-12)


def test_normdist_worked_check():
    assert round(float(calculate_normdist(2.828, 2.915, 1.0)), 4) == 0.3974


def test_distances_from_cell_centres(task1):
    d = cell_landmark_distances(task1)
    assert d.shape == (25, 4)
    # cell 1 (-2, 2): yellow NW at (-2.5, 2.5) is 0.707 m away, blue SE at (2.5, -2.5) 6.364 m
    assert d[0, 0] == pytest.approx(np.hypot(0.5, 0.5))
    assert d[0, 3] == pytest.approx(np.hypot(4.5, 4.5))


def test_true_distances_pick_every_cell(task1):
    d = cell_landmark_distances(task1)
    for cell in range(1, 26):
        p = cell_probabilities(d, d[cell - 1])
        assert p.sum() == pytest.approx(1.0)
        assert int(np.argmax(p)) + 1 == cell


def test_likelihood_is_product_over_seen_landmarks(task1):
    d = cell_landmark_distances(task1)
    measured = np.array([2.0, np.nan, 3.0, np.nan])
    expected = norm.pdf(d[:, 0], 2.0, 1.0) * norm.pdf(d[:, 2], 3.0, 1.0)
    np.testing.assert_allclose(cell_likelihood(d, measured), expected, rtol=1e-12)
    np.testing.assert_array_equal(cell_likelihood(d, np.full(4, np.nan)), np.ones(25))


def test_sigma_changes_peak_not_argmax(task1):
    d = cell_landmark_distances(task1)
    measured = d[12] + np.array([0.1, -0.05, 0.0, 0.08])
    wide, narrow = cell_probabilities(d, measured, 1.0), cell_probabilities(d, measured, 0.25)
    assert np.argmax(wide) == np.argmax(narrow) == 12
    assert narrow.max() > wide.max()


def test_normalise_all_zero_is_uniform():
    np.testing.assert_allclose(normalise(np.zeros(4)), np.full(4, 0.25))
