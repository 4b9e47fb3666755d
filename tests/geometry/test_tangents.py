import casadi as ca
import numpy as np
import pytest

from optdesign.geometry import common_tangent, relative_angle, tangent_pair


def signed_distance(px, py, psi, x0, y0):
    """Distance of (px, py) from the line through (x0, y0) with left normal psi."""
    return (px - x0) * np.cos(psi) + (py - y0) * np.sin(psi)


@pytest.mark.parametrize("crossed", [False, True])
def test_tangent_line_touches_both_circles_on_the_stated_sides(crossed):
    rng = np.random.default_rng(1)
    n = 500
    dx, dy = rng.uniform(5, 12, n), rng.uniform(-3, 3, n)
    r_from, r_to = rng.uniform(0.5, 2, n), rng.uniform(0, 2, n)
    t = common_tangent(dx, dy, r_from, r_to, crossed)
    x0, y0 = r_from * np.cos(t.psi), r_from * np.sin(t.psi)  # touching point on "from"
    # Errors today over the 500 pairs: 4.4e-16, 2.9e-15 and 3.6e-15 mm; the
    # tolerances are about 3x.
    # "from" (at the origin) lies on the right: signed distance -r_from.
    np.testing.assert_allclose(signed_distance(0, 0, t.psi, x0, y0), -r_from, rtol=0, atol=1.5e-15)
    side = 1.0 if crossed else -1.0
    np.testing.assert_allclose(signed_distance(dx, dy, t.psi, x0, y0), side * r_to, rtol=0, atol=9e-15)
    # The length runs to the foot of the other centre's perpendicular.
    ux, uy = np.sin(t.psi), -np.cos(t.psi)  # direction of travel
    along = (dx - x0) * ux + (dy - y0) * uy
    np.testing.assert_allclose(along, t.length, rtol=0, atol=1.1e-14)


def test_reference_angle_keeps_psi_continuous_through_pi():
    a = np.linspace(-0.3, 0.3, 101)
    t = common_tangent(-10 * np.cos(a), 10 * np.sin(a), 1.0, 0.5, False, ref_angle=np.pi)
    assert np.max(np.abs(np.diff(t.psi))) < 0.01


def test_relative_angle_is_signed():
    assert relative_angle(1, 0, 0, 1) == pytest.approx(np.pi / 2, abs=1e-15)
    assert relative_angle(1, 0, 0, -1) == pytest.approx(-np.pi / 2, abs=1e-15)
    assert relative_angle(1, 0, -1, 1e-300) == pytest.approx(np.pi, abs=1e-15)  # (-pi, pi]
    s = np.sqrt(0.5)  # from a unit vector off the axes: (s, s) to (0, 1) is +45 deg, to (1, 0) -45 deg
    assert relative_angle(s, s, 0, 1) == pytest.approx(np.pi / 4, abs=1e-15)
    assert relative_angle(s, s, 2, 0) == pytest.approx(-np.pi / 4, abs=1e-15)


def test_default_reference_is_the_x_axis():
    """Without ref_angle, psi is measured from +x, in (-pi, pi] about it: a
    circle 2.5 rad below the axis gives psi = -2.5 + acos(offset / dist),
    not that plus 2 pi."""
    t = common_tangent(10 * np.cos(-2.5), 10 * np.sin(-2.5), 1.0, 0.5, False)
    assert t.psi == pytest.approx(-2.5 + np.arccos(0.5 / 10), abs=1e-15)


@pytest.mark.parametrize("ref_angle", [0.0, np.pi])
def test_the_pair_is_the_two_common_tangents_bit_for_bit_and_symbolically(ref_angle):
    """tangent_pair shares one distance and direction: the same floats as two
    common_tangent calls numerically; through CasADi symbols the same values
    and the same derivatives (to rounding: the shared nodes sum their adjoints)."""
    rng = np.random.default_rng(2)
    a = rng.uniform(-1.2, 1.2, 200) + ref_angle
    dx, dy = 9 * np.cos(a), 9 * np.sin(a)
    r_from, r_to = rng.uniform(0.5, 2, 200), rng.uniform(0, 2, 200)
    ext, crossed = tangent_pair(dx, dy, r_from, r_to, ref_angle)
    for got, is_crossed in ((ext, False), (crossed, True)):
        want = common_tangent(dx, dy, r_from, r_to, is_crossed, ref_angle)
        assert np.array_equal(got.psi, want.psi) and np.array_equal(got.length, want.length)
    x = ca.SX.sym("x", 4)
    flat = lambda ts: ca.vertcat(*(v for t in ts for v in (t.psi, t.length)))  # noqa: E731
    pair = flat(tangent_pair(x[0], x[1], x[2], x[3], ref_angle))
    two = flat([common_tangent(x[0], x[1], x[2], x[3], c, ref_angle) for c in (False, True)])
    f = ca.Function("f", [x], [pair, two, ca.jacobian(pair, x), ca.jacobian(two, x)]).map(200)
    v_pair, v_two, j_pair, j_two = (np.asarray(o) for o in f(np.vstack([dx, dy, r_from, r_to])))
    num = np.vstack([v for t in (ext, crossed) for v in (t.psi, t.length)])
    np.testing.assert_allclose(v_pair, num, rtol=0, atol=1e-13)
    np.testing.assert_allclose(v_two, num, rtol=0, atol=1e-13)
    np.testing.assert_allclose(j_pair, j_two, rtol=1e-12, atol=1e-14)
