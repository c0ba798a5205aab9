import numpy as np

from lab4.localization.belief_scale import log_levels


def test_levels_fall_one_per_decade_to_zero():
    belief = np.array([[1.0, 0.1], [1e-3, 1e-9]]) * 0.25
    assert np.allclose(log_levels(belief, 4.0), [[1.0, 0.75], [0.25, 0.0]])
    assert (log_levels(np.zeros((3, 2)), 4.0) == 0).all()
    assert log_levels(np.array([[0.0, 2.0]]), 8.0).tolist() == [[0.0, 1.0]]
