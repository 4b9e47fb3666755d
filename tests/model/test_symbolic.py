"""The CasADi path equals the numpy path, and its derivatives are right.

The "symbolic equals numeric" tests check the numpy/CasADi switch of
geometry/backend.py (one formula, two evaluators), not the model: both paths
run the same closure code. The model itself is checked in test_closure.py and
test_kinematics.py against geometry rebuilt by hand and closed forms.
"""

import casadi as ca
import numpy as np
import pytest

from optdesign.model import Design, simulate
from optdesign.model.closure import drive_loop
from optdesign.model.symbolic import stroke_function, theta_function

DESIGNS = [
    Design(1.7, 1.2, 1.9, 10.15, 34.7),
    Design(1.0, 1.285, 1.785, 8.0, 34.7),
    Design(2.5, 0.9, 0.0, 6.0, 30.0),
    Design(3.0, 1.1, 1.5, 6.0, 30.0),  # r0 + r3 + r1 close to d
]


@pytest.mark.parametrize("side", ["left", "right"])
def test_symbolic_theta_equals_numeric_over_thousands_of_angles(side):
    """The numpy/CasADi switch, not the model: 5.3e-15 rad apart at worst today."""
    alpha = np.linspace(-np.pi, 3 * np.pi, 4000)
    fn = theta_function(side).map(alpha.size)
    for design in DESIGNS:
        sym = np.asarray(fn(alpha[None, :], design.as_vector())[0]).ravel()
        num = drive_loop(alpha, side, *design.as_vector()).theta
        np.testing.assert_allclose(sym, num, rtol=0, atol=1.6e-14)


@pytest.mark.parametrize("design", DESIGNS)
def test_symbolic_stroke_equals_numeric_stroke(design):
    """The rootfinder's turning points against simulate's Newton refinement
    (the same theta Function): 1.8e-15 rad (stroke) and 8.9e-16 rad (crank
    angle) apart at worst today."""
    k = simulate(design, 3600)
    for side, turning in (("left", k.left), ("right", k.right)):
        stroke, a_max, a_min = stroke_function(side)(design.as_vector())
        assert float(stroke) == pytest.approx(turning.stroke, abs=6e-15)
        assert float(a_max) % (2 * np.pi) == pytest.approx(turning.alpha_max, abs=3e-15)


def test_dtheta_dalpha_matches_finite_differences(table2):
    """Central differences at h = 1e-6: 1.2e-9 off at worst today."""
    fn = theta_function("left")
    p = table2.as_vector()
    h = 1e-6
    for a in np.linspace(0, 2 * np.pi, 13):
        fd = (float(fn(a + h, p)[0]) - float(fn(a - h, p)[0])) / (2 * h)
        assert float(fn(a, p)[1]) == pytest.approx(fd, abs=4e-9)


@pytest.mark.parametrize("design", DESIGNS[:3])
def test_stroke_derivatives_match_finite_differences(design):
    """Central differences at h = 1e-5: 7.8e-10 rad/mm off at worst today;
    one-sided at r3 = 0, 9.6e-7 (first order in h)."""
    p = ca.MX.sym("p", 5)
    jac = ca.Function("j", [p], [ca.jacobian(stroke_function("left")(p)[0], p)])
    exact = np.asarray(jac(design.as_vector())).ravel()
    names = ("r0", "r1", "r3", "d", "L")
    for i, name in enumerate(names):
        h = 1e-5
        v = getattr(design, name)
        lo = v - h if v > h else v  # one-sided at r3 = 0
        up = simulate(design.with_(**{name: v + h}), 720).stroke_left
        dn = simulate(design.with_(**{name: lo}), 720).stroke_left
        fd = (up - dn) / (v + h - lo)
        if lo < v:
            assert exact[i] == pytest.approx(fd, abs=2.4e-9), name
        else:  # one-sided at r3 = 0, first order in h; the stroke is even in r3
            assert exact[i] == pytest.approx(fd, abs=3e-6), name
    assert abs(exact[4]) < 1e-9  # L only shifts the angle


def test_point_bearing_stroke_gradient_is_that_of_2_r0_over_r1():
    """Stroke = 2 r0 / r1 exactly with r3 = 0 (test_kinematics): its gradient
    is (2 / r1, -2 r0 / r1^2, 0, 0, 0); the stroke is even in r3."""
    p = ca.MX.sym("p", 5)
    jac = ca.Function("j", [p], [ca.jacobian(stroke_function("left")(p)[0], p)])
    r0, r1 = 2.5, 0.9
    exact = np.asarray(jac([r0, r1, 0.0, 6.0, 30.0])).ravel()
    np.testing.assert_allclose(exact, [2 / r1, -2 * r0 / r1**2, 0, 0, 0], rtol=0, atol=1e-14)


@pytest.mark.parametrize("d", [4.0, 10.15])
def test_turning_guesses_are_the_point_bearings_turning_points(d):
    """Numbers in, numbers out (the NLP's start): for r3 = 0 the guesses are
    exact, pi - asin(r1/d) and -asin(r1/d) for the left roller (the pin on
    the roller's tangents through the gear centre); the right roller's are
    half a turn on."""
    from optdesign.model.symbolic import turning_guesses

    lag = np.arcsin(1.2 / d)
    assert turning_guesses("left", 1.2, d) == pytest.approx((np.pi - lag, -lag), abs=1e-15)
    assert turning_guesses("right", 1.2, d) == pytest.approx((2 * np.pi - lag, np.pi - lag), abs=1e-15)
    k = simulate(Design(1.7, 1.2, 0.0, d, 2 * d + 10), 720)
    assert k.left.alpha_max == pytest.approx(np.pi - lag, abs=2e-15)
    assert k.left.alpha_min == pytest.approx(2 * np.pi - lag, abs=2e-15)
