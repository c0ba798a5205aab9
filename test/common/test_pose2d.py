import math

import numpy as np
import pytest

from lab4.common.pose2d import between, compose, wrap


def test_compose_and_between_are_inverse():
    a = (1.65, 0.15, math.radians(90))
    b = (0.3, -0.2, 0.4)
    c = compose(a, b)
    assert c == pytest.approx((1.65 + 0.2, 0.15 + 0.3, math.radians(90) + 0.4))
    assert between(a, c) == pytest.approx(b)


def test_wrap():
    assert wrap(3 * math.pi) == pytest.approx(-math.pi)
    assert wrap(-0.5) == pytest.approx(-0.5)
    assert wrap(2 * math.pi + 0.25) == pytest.approx(0.25)


def test_second_pose_may_be_arrays():
    a = (1.0, 2.0, math.radians(90))
    b = (np.array([0.0, 1.0]), np.array([1.0, 0.0]), np.array([0.0, 4.0]))
    x, y, theta = compose(a, b)
    assert np.allclose(x, [0.0, 1.0]) and np.allclose(y, [2.0, 3.0])
    back = between(a, (x, y, theta))
    assert np.allclose(back[0], b[0]) and np.allclose(back[1], b[1])
    assert np.allclose(back[2], wrap(b[2]))
