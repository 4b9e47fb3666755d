"""The shared collocation pieces against closed-form answers."""

import casadi as ca
import numpy as np

from optdesign.solvers import Opti
from optdesign.solvers.collocation import angle_jet, hermite_simpson_periodic, stationary_extremes


def _oscillator():
    x = ca.SX.sym("x", 2)
    w = ca.SX.sym("w")
    return ca.Function("f", [x, w], [ca.vertcat(x[1], -w * w * x[0])])


def test_hermite_simpson_gaps_vanish_on_a_periodic_orbit_at_fourth_order():
    """x = (cos 3t, -3 sin 3t) closes every gap to O(h^5): 8x the nodes shrink the
    worst gap by more than 8^4; the orbit of another frequency leaves large gaps."""
    def worst_gap(N, amp=1.0, w=3.0):
        t = np.linspace(0, 2 * np.pi, N, endpoint=False)
        X = ca.DM(np.vstack([amp * np.cos(3 * t), -3 * amp * np.sin(3 * t)]))
        W = ca.DM(np.full((1, N), w))
        gap, _ = hermite_simpson_periodic(_oscillator().map(N), X, (W,), (W,), 2 * np.pi / N)
        return float(np.max(np.abs(np.asarray(gap))))

    coarse, fine = worst_gap(60), worst_gap(480)
    assert fine < coarse / 8**4
    assert worst_gap(480, w=3.1) > 1e3 * fine  # the wrong frequency leaves gaps


def test_angle_jet_is_the_value_and_the_slope():
    p = ca.MX.sym("p")
    jet = angle_jet(lambda a: [ca.sin(p * a), a * a], plain=(p,), inputs=(p,))
    value = np.asarray(jet(0.3, 2.0)).ravel()
    np.testing.assert_allclose(value, [np.sin(0.6), 2 * np.cos(0.6), 0.09, 0.6, 2.0], rtol=1e-12)


def test_stationary_extremes_hold_the_maximum_and_minimum():
    """max and min of sin(a) + 0.5 on (0, 2 pi): 1.5 at pi/2, -0.5 at 3 pi/2."""
    a = ca.SX.sym("a")
    g = ca.sin(a) + 0.5
    fn = ca.Function("g", [a], [g, ca.jacobian(g, a), ca.hessian(g, a)[0]])
    opti = Opti()
    a_max = opti.variable(1.2, 1.0, 0.0, np.pi)
    a_min = opti.variable(4.0, 1.0, np.pi, 2 * np.pi)
    hi, lo = stationary_extremes(opti, "sine", fn, a_max, a_min)
    opti.minimize(0)
    sol = opti.run()
    assert sol.success
    assert [c.name for c in opti.named] == ["sine_max", "sine_min", "sine_max_is_max", "sine_min_is_min"]
    np.testing.assert_allclose([sol.value(hi), sol.value(lo)], [1.5, -0.5], atol=1e-9)
