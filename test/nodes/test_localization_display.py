"""localization_display's pure parts: the belief heat-map scale and the REP 105 map -> odom."""
import math

import numpy as np
import pytest

from lab4.common.pose2d import compose
from lab4.nodes.localization_display import BELIEF_TOP, belief_to_occupancy, map_to_odom


def test_occupancy_rows_run_along_y():
    belief = np.zeros((4, 3))   # [i, j], i along x
    belief[3, 1] = 1.0
    cells = belief_to_occupancy(belief, 3.0)
    assert cells.shape == (3, 4) and cells.dtype == np.int8
    assert cells.ravel()[1 * 4 + 3] == BELIEF_TOP      # OccupancyGrid index j * width + i
    assert np.count_nonzero(cells) == 1


def test_occupancy_log_scale():
    belief = np.array([[1.0, 1e-1, 1e-3, 1e-7, 0.0]])
    cells = belief_to_occupancy(belief, 6.0)[:, 0]
    assert list(cells) == [BELIEF_TOP, math.ceil(BELIEF_TOP * 5 / 6), math.ceil(BELIEF_TOP / 2),
                           0, 0]


def test_occupancy_of_an_empty_belief_is_blank():
    assert not belief_to_occupancy(np.zeros((5, 4)), 6.0).any()


@pytest.mark.parametrize('estimate, odom', [
    ((1.65, 0.15, math.pi / 2), (0.0, 0.0, 0.0)),
    ((4.2, 3.1, -2.5), (1.3, -0.7, 0.9)),
])
def test_map_to_odom_composes_to_the_estimate(estimate, odom):
    through = compose(map_to_odom(estimate, odom), odom)
    assert np.allclose(through[:2], estimate[:2])
    assert abs(math.remainder(through[2] - estimate[2], 2 * math.pi)) < 1e-12
