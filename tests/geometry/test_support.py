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
    assert FourierSupport.circle(1.0).order == 0  # a plain circle has no harmonics
    first = FourierSupport.circle(1.0, 1, dx=0.1, dy=0.2)  # order 1 carries the centre
    assert (first.a[1], first.b[1]) == (0.1, 0.2)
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


def test_a_three_lobed_profile_in_closed_form():
    """h = 1 + 0.04 cos 3 phi + 0.03 sin 3 phi: h' and h'' by hand, and the
    arc antiderivative H with H' = h + h'' = 1 - 8 (0.04 cos 3 phi + 0.03 sin 3 phi),
    so H(phi) - H(0) = phi - (8/3) (0.04 sin 3 phi - 0.03 cos 3 phi + 0.03)."""
    a, b = np.zeros(4), np.zeros(4)
    a[0], a[3], b[3] = 1.0, 0.04, 0.03
    p = FourierSupport(a, b)
    c, s = np.cos(3 * PHI), np.sin(3 * PHI)
    np.testing.assert_allclose(p.h(PHI), 1 + 0.04 * c + 0.03 * s, rtol=0, atol=1e-15)
    np.testing.assert_allclose(p.dh(PHI), 3 * (0.03 * c - 0.04 * s), rtol=0, atol=1e-15)
    np.testing.assert_allclose(p.d2h(PHI), -9 * (0.04 * c + 0.03 * s), rtol=0, atol=2e-15)
    H = p.arc(PHI) - p.arc(0.0)
    np.testing.assert_allclose(H, PHI - 8 / 3 * (0.04 * s - 0.03 * c + 0.03), rtol=0, atol=1e-14)


def test_support_of_a_triangle_and_a_fitted_off_centre_circle():
    """Triangle (0, 0), (1, 0), (0, 2): h = max(0, cos, 2 sin). A 2000-gon of
    the circle of radius 1 at (0.2, -0.1): a1 = 0.2, b1 = -0.1 and no higher
    harmonics to 1e-16; a0 = 1 less the polygon's mean sagitta, 4.1e-7 mm."""
    h = support_of_points(np.array([0, 1, 0.0]), np.array([0, 0, 2.0]), PHI)
    np.testing.assert_allclose(h, np.maximum.reduce([0 * PHI, np.cos(PHI), 2 * np.sin(PHI)]), rtol=0, atol=1e-15)
    t = np.linspace(0, 2 * np.pi, 2000, endpoint=False)
    f = fit_support(0.2 + np.cos(t), -0.1 + np.sin(t), 4)
    assert f.a[0] == pytest.approx(1.0, abs=1.2e-6)
    np.testing.assert_allclose([f.a[1], f.b[1]], [0.2, -0.1], rtol=0, atol=3e-16)
    np.testing.assert_allclose(np.r_[f.a[2:], f.b[2:]], 0.0, rtol=0, atol=3e-17)
