"""Support functions against closed forms: circles, an ellipse, a square.
Errors measured today are given; tolerances are about 3x."""

import numpy as np
import pytest
from scipy.special import ellipe

from optdesign.geometry.support import FourierSupport, fit_support, support_of_points

PHI = np.linspace(0, 2 * np.pi, 1000, endpoint=False)
A, B = 1.3, 1.1


@pytest.fixture(scope="module")
def ellipse():
    t = np.linspace(0, 2 * np.pi, 4000, endpoint=False)
    return fit_support(A * np.cos(t), B * np.sin(t), 40)


def test_off_centre_circle():
    """h = r + dx cos + dy sin; its points are the circle; radius of
    curvature r; arc length r phi. Errors today: 0, 4.4e-16, 2.2e-16, 0."""
    c = FourierSupport.circle(1.3, 3, dx=0.2, dy=-0.1)
    np.testing.assert_allclose(c.h(PHI), 1.3 + 0.2 * np.cos(PHI) - 0.1 * np.sin(PHI), rtol=0, atol=1e-15)
    x, y = c.point(PHI)
    np.testing.assert_allclose(x, 0.2 + 1.3 * np.cos(PHI), rtol=0, atol=1.5e-15)
    np.testing.assert_allclose(y, -0.1 + 1.3 * np.sin(PHI), rtol=0, atol=1.5e-15)
    np.testing.assert_allclose(c.radius_of_curvature(PHI), 1.3, rtol=0, atol=1e-15)
    np.testing.assert_allclose(c.arc(PHI), 1.3 * PHI, rtol=0, atol=1e-15)
    assert c.order == 3
    with pytest.raises(ValueError, match="order >= 1"):
        FourierSupport.circle(1.0, 0, dx=0.1)


def test_fitted_ellipse(ellipse):
    """h = sqrt(a^2 cos^2 + b^2 sin^2), radius of curvature (a b)^2 / h^3,
    perimeter 4 a E(e^2). Errors today: h 1.4e-7 mm (the 4000-gon's sagitta
    is 4e-7), points off the ellipse 2.2e-7, curvature 2.2e-5 mm,
    perimeter 7.5e-7 mm."""
    h = np.sqrt((A * np.cos(PHI)) ** 2 + (B * np.sin(PHI)) ** 2)
    np.testing.assert_allclose(ellipse.h(PHI), h, rtol=0, atol=4e-7)
    x, y = ellipse.point(PHI)
    np.testing.assert_allclose((x / A) ** 2 + (y / B) ** 2, 1.0, rtol=0, atol=7e-7)
    np.testing.assert_allclose(ellipse.radius_of_curvature(PHI), (A * B) ** 2 / h**3, rtol=0, atol=7e-5)
    perimeter = ellipse.arc(2 * np.pi) - ellipse.arc(0.0)
    assert perimeter == pytest.approx(4 * A * ellipe(1 - (B / A) ** 2), abs=2.5e-6)


def test_derivatives_match_finite_differences(ellipse):
    """h', h'' and H' = h + h'' by central differences (h = 1e-5): 7.3e-11,
    5.5e-11 and 3.0e-10 off today."""
    e, s = ellipse, 1e-5
    np.testing.assert_allclose(e.dh(PHI), (e.h(PHI + s) - e.h(PHI - s)) / (2 * s), rtol=0, atol=2.2e-10)
    np.testing.assert_allclose(e.d2h(PHI), (e.dh(PHI + s) - e.dh(PHI - s)) / (2 * s), rtol=0, atol=1.7e-10)
    np.testing.assert_allclose(e.radius_of_curvature(PHI), (e.arc(PHI + s) - e.arc(PHI - s)) / (2 * s),
                               rtol=0, atol=9e-10)


def test_support_of_a_square_is_exact():
    x, y = np.array([1, -1, -1, 1.0]), np.array([1, 1, -1, -1.0])
    np.testing.assert_allclose(support_of_points(x, y, PHI), np.abs(np.cos(PHI)) + np.abs(np.sin(PHI)), rtol=0, atol=1e-15)
