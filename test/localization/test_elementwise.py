import math

import numpy as np
import pytest

from lab4.localization import elementwise
from lab4.localization.elementwise import ARRAYS, FLOATS


def test_the_normal_cdf_without_scipy_is_math_erfc_s_to_1e_14():
    x = np.concatenate([np.linspace(-10.0, 10.0, 40001),
                        np.random.default_rng(0).normal(0.0, 3.0, 20000)])
    exact = np.array([0.5 * math.erfc(-v / math.sqrt(2.0)) for v in x.tolist()])
    assert np.abs(ARRAYS.ndtr(x) - exact).max() < 1e-14
    assert [FLOATS.ndtr(v) for v in (-1.0, 0.0, 2.5)] == pytest.approx(
        [0.5 * math.erfc(v / math.sqrt(2.0)) for v in (1.0, 0.0, -2.5)], rel=1e-15)
    assert np.array_equal(ARRAYS.ndtrs([x[:5], x[5:10]]), ARRAYS.ndtr(np.array([x[:5], x[5:10]])))


def test_one_state_is_floats_several_are_arrays():
    one = np.arange(10.0).reshape(10, 1)
    xp, rows, index = elementwise.rows(one, np.array([[1], [2], [3]]))
    assert xp is FLOATS and rows == list(range(10)) and index == [1, 2, 3]
    assert all(type(v) is float for v in rows)
    two = np.arange(20.0).reshape(10, 2)
    xp, rows = elementwise.rows(two)
    assert xp is ARRAYS and len(rows) == 10 and np.shares_memory(rows[3], two)
    # store() writes a formula's results back, for either.
    elementwise.store(one, FLOATS, [-1.0, -2.0], 4)
    elementwise.store(two, ARRAYS, [np.zeros(2), np.ones(2)], 4)
    assert one[4:6, 0].tolist() == [-1.0, -2.0] and two[4:6].tolist() == [[0, 0], [1, 1]]
    # The same functions by name: round halves to even as np.rint does.
    assert [FLOATS.rint(v) for v in (0.5, 1.5, -2.5)] == ARRAYS.rint([0.5, 1.5, -2.5]).tolist()
