import numpy as np
import pytest

from optdesign.cam.smoothing import certify, polar_to_xy, smooth_convex, turning


def ellipse_polar(a, b, M):
    psi = 2 * np.pi * np.arange(M) / M
    return a * b / np.sqrt((b * np.cos(psi)) ** 2 + (a * np.sin(psi)) ** 2)


def test_the_linear_test_agrees_with_the_turn_of_the_polygon():
    rng = np.random.default_rng(0)
    for _ in range(20):
        rho = 1.2 + 0.15 * rng.standard_normal(90)
        u = 1 / rho
        x, y = polar_to_xy(rho)
        ax, ay = x - np.roll(x, 1), y - np.roll(y, 1)
        bx, by = np.roll(x, -1) - x, np.roll(y, -1) - y
        left = ax * by - ay * bx > 0
        np.testing.assert_array_equal(turning(u, 2 * np.pi / 90) > 0, left)


def test_a_dented_profile_comes_out_convex_and_near():
    M = 360
    rho = np.full(M, 1.2)
    rho[100:110] -= 0.1  # a dent
    out = smooth_convex(rho, min_radius_of_curvature=0.2)
    cert = certify(*polar_to_xy(out), 0.2)
    assert cert.convex and cert.meets_min_radius
    # No sample needs to move by more than the dent's depth (0.1 mm): filling
    # it is convex. That is a bound, not a measured figure (today 0.061 mm).
    assert np.max(np.abs(out - rho)) < 0.1
    # Far from the dent nothing moves, to the QP's precision: 2.3e-13 mm today.
    np.testing.assert_allclose(out[200:300], 1.2, rtol=0, atol=1e-12)


def test_a_convex_profile_is_left_unchanged():
    rho = ellipse_polar(1.3, 1.1, 720)
    out = smooth_convex(rho, min_radius_of_curvature=0.3)
    np.testing.assert_allclose(out, rho, rtol=0, atol=1e-12)  # 3.3e-13 mm today


def test_certificate_catches_a_reflex_vertex_and_a_sharp_corner():
    rho = np.full(120, 1.0)
    rho[10] = 0.9
    assert not certify(*polar_to_xy(rho)).convex
    sq = np.array([0, 1, 1, 0.0]), np.array([0, 0, 1, 1.0])
    cert = certify(*sq, 1.0)
    assert cert.convex and not cert.meets_min_radius
    assert cert.min_radius_of_curvature == pytest.approx(np.sqrt(2) / 2, abs=1e-15)
