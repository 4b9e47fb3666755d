"""The Chebyshev-box LP against cases done by hand. Clarabel's errors today
are given in each test; the tolerances are about 3x."""

import numpy as np
import pytest

from optdesign.design.tolerance import chebyshev_box

SQUARE = (np.array([[1, 0], [0, 1], [-1, 0], [0, -1]]), np.array([1, 1, 0, 0]))


def test_unit_square_centre_and_half_width():
    t, c, binding = chebyshev_box(*SQUARE)
    assert t == pytest.approx(0.5, abs=1.2e-10)  # 3.8e-11
    np.testing.assert_allclose(c, [0.5, 0.5], rtol=0, atol=1e-15)  # 1.1e-16
    assert sorted(binding) == [0, 1, 2, 3]


def test_fixed_centre_is_limited_by_the_nearest_face():
    t, c, binding = chebyshev_box(*SQUARE, center=[0.2, 0.5])
    assert t == pytest.approx(0.2, abs=4e-10)  # 1.4e-10
    assert binding == [2]  # x >= 0


def test_triangle_box_touches_the_hypotenuse_with_both_corners():
    """x, y >= 0, x + y <= 1: the box corner (c+t, c+t) meets x + y = 1 when 4t = 1."""
    A = np.array([[-1, 0], [0, -1], [1, 1]])
    t, c, _ = chebyshev_box(A, np.array([0, 0, 1]))
    assert t == pytest.approx(0.25, abs=1e-11)  # 2.7e-12
    np.testing.assert_allclose(c, [0.25, 0.25], rtol=0, atol=1.2e-10)  # 4.1e-11


def test_trust_region_limits_the_move():
    t, c, _ = chebyshev_box(*SQUARE, center=[0.1, 0.5], trust=0.1)
    np.testing.assert_allclose(c, [0.2, 0.5], rtol=0, atol=1e-9)  # 3.4e-10
    assert t == pytest.approx(0.2, abs=3.4e-9)  # 1.1e-9


def test_a_point_outside_has_no_tolerance():
    t, _, _ = chebyshev_box(*SQUARE, center=[1.5, 0.5])
    assert t == 0.0
