"""Issue 14: strings only pull, loads where they act, a motor and gear that
cannot push energy backwards for free, the string-wing mode."""

import casadi as ca
import numpy as np
import pytest
from numpy.testing import assert_allclose

from optdesign.loads.model import OUTPUTS, as_vector, jets, loads_node_function, mechanics
from optdesign.loads.periodic import collocation, judge, kinematic_beta
from optdesign.loads.rollers import CircleRoller
from optdesign.loads.run import resonance
from optdesign.model import Design

NODES = 120


def out_of(p, name):
    return p.out[OUTPUTS.index(name)]


@pytest.fixture(scope="module")
def everything_on(circle, model):
    """Every loss on, the capstan too (mu_s = 0.2, in its 0.1-0.3 range)."""
    m = model.with_(mu_s=0.2)
    p = collocation(circle, m, NODES)
    assert p.success
    return m, p, judge(circle, m, p, 3)


def test_energy_balance_per_turn_with_every_loss_on(everything_on):
    """Crank work = the six losses integrated one by one + the stored energy's
    change, to 1e-3 of the work; and every loss takes energy out."""
    m, p, j = everything_on
    losses = {k: v for k, v in j.losses.items() if k != "gear"}
    assert set(losses) == {"hysteresis", "bearing", "axles", "capstan", "crank_drag", "air"}
    assert all(v > 0 for v in losses.values()), losses
    assert abs(j.work - sum(losses.values()) - j.energy_change) < 1e-3 * abs(j.work)
    assert j.losses["gear"] > 0


def test_tension_and_gear_loss_are_never_negative(everything_on):
    """A string only pulls (its damping acts only while taut), and the gear's
    loss is >= 0 whichever way power flows."""
    m, p, j = everything_on
    for T in (j.series("T_left"), j.series("T_right"), out_of(p, "T_left"), out_of(p, "T_right")):
        assert T.min() >= 0.0
    assert j.series("gear_loss").min() >= 0.0
    assert j.series("tau_crank").min() < 0  # the wing drives the crank back part of the turn
    assert j.series("current").min() >= 0.0  # and the supply sinks no current


def test_bearing_resultant_by_hand_two_strands_at_known_angles(model):
    """r1 = r3 and the crank at alpha = 0: the left loop's external strand is
    horizontal (pull on the bearing (-1, 0) per newton), its crossed one runs
    down at gamma, sin gamma = (r1 + r3) / (d + r0), pull (-cos g, sin g); the
    right loop (underneath, at distance d - r0; the left one turned by pi) pulls
    (1, 0) and (cos g', -sin g').
    The bearing's load is the vector sum of the four, not T_L + T_R."""
    r0, r, d = 1.7, 1.2, 10.15
    roller = CircleRoller(Design(r0, r, r, d, 34.7))
    a = np.array([0.0])
    g = np.arcsin(2 * r / (d + r0))
    gp = np.arcsin(2 * r / (d - r0))
    assert_allclose(np.ravel(roller.pulls(a, "left")), [-1 - np.cos(g), np.sin(g)], atol=1e-12)
    assert_allclose(np.ravel(roller.pulls(a, "right")), [1 + np.cos(gp), -np.sin(gp)], atol=1e-12)
    m = model.lossless().with_(s0=0.05)
    al, be = ca.SX.sym("a"), ca.SX.sym("b")
    mech = mechanics(roller, m, al, be, 0.0, 0.0)
    f = ca.Function("f", [al, be], [mech["T"], mech["bearing_load"], mech["axle_load"]])
    b0 = float(kinematic_beta(roller, a)[0])
    for beta in (b0 - 1e-3, b0, b0 + 1e-3):
        T, load, axles = (np.ravel(np.asarray(v, float)) for v in f(0.0, beta))
        TL, TR = T
        F = TL * np.array([-1 - np.cos(g), np.sin(g)]) + TR * np.array([1 + np.cos(gp), -np.sin(gp)])
        assert load[0] == pytest.approx(np.hypot(*F), abs=1e-6)
        assert load[0] < TL + TR  # the loops cancel in part: below issue 8's scalar sum
        assert_allclose(axles, [TL * 2 * np.cos(g / 2), TR * 2 * np.cos(gp / 2)], rtol=1e-12)


def old_current(m, omega, tau):
    """Issue 8's motor: i = I0 + (tau / (N eta) + b N omega) / k_t, either sign."""
    mo = m.motor
    return mo.I0 + (tau / (mo.N * mo.eta) + mo.b * mo.N * omega) / mo.kt


def old_crank_accel(m, omega, tau):
    mo = m.motor
    i = (m.voltage - 1e-3 * mo.kt * mo.N * omega) / mo.R
    return (mo.N * mo.eta * (mo.kt * (i - mo.I0) - mo.b * mo.N * omega) - tau) / (mo.N**2 * mo.eta * mo.Jm), i


def states(drive, n=50, seed=3):
    rng = np.random.default_rng(seed)
    x = [rng.uniform(-1, 1, n), rng.uniform(-80, 80, n)]
    if drive == "voltage":
        x.append(rng.uniform(20, 120, n))
    return np.vstack(x), rng.uniform(0, 2 * np.pi, n)


@pytest.mark.parametrize("drive", ["frequency", "voltage"])
def test_regenerative_with_symmetric_gear_is_issue_8s_motor(circle, model, drive):
    """regen = 1 and eta_b = 1 / eta: the current (and the crank's acceleration)
    are the old symmetric model's at any state, negative currents included."""
    m = model.with_(drive=drive).with_motor(regen=1.0, eta_b=1.0 / model.motor.eta)
    x, a = states(drive)
    dx, out = (np.asarray(v) for v in loads_node_function(drive).map(a.size)(x, jets(circle, a), as_vector(m)))
    tau, cur = out[OUTPUTS.index("tau_crank")], out[OUTPUTS.index("current")]
    omega = 2 * np.pi * m.frequency if drive == "frequency" else x[2]
    if drive == "frequency":
        assert_allclose(cur, old_current(m, omega, tau), rtol=1e-12, atol=1e-12)
    else:
        wdot, i = old_crank_accel(m, omega, tau)
        assert_allclose(cur, i, rtol=1e-12, atol=1e-12)
        assert_allclose(dx[2] * omega, wdot, rtol=1e-9, atol=1e-9 * np.max(np.abs(wdot)))
    assert cur.min() < 0  # these states include generating ones


@pytest.mark.parametrize("drive", ["frequency", "voltage"])
def test_a_supply_that_sinks_no_current(circle, model, drive):
    """regen = 0: the same states give current >= 0 (to the smooth max's 0.05 mA
    at zero), equal to the regenerative one where that is well positive."""
    x, a = states(drive)
    runs = {}
    for regen in (0.0, 1.0):
        m = model.with_(drive=drive).with_motor(regen=regen)
        runs[regen] = np.asarray(loads_node_function(drive).map(a.size)(x, jets(circle, a), as_vector(m))[1])
    i0, i1 = runs[0.0][OUTPUTS.index("current")], runs[1.0][OUTPUTS.index("current")]
    assert i0.min() >= 0 and i1.min() < 0
    well = i1 > 0.01
    assert_allclose(i0[well], i1[well], rtol=1e-5)


def test_zero_friction_and_lossless_gearing_is_the_lossless_model(circle, model):
    """No friction, no hysteresis, no air, eta = eta_b = 1, regen: the crank's
    torque is dU/dalpha alone (the work per turn zero, to the node mean's
    discretisation) and the current
    I0 + tau / (N k_t) exactly, as issue 8's lossless model."""
    m = model.lossless().with_motor(eta=1.0, eta_b=1.0, regen=1.0)
    p = collocation(circle, m, NODES)
    assert p.success
    tau = out_of(p, "tau_crank")
    assert_allclose(out_of(p, "current"), m.motor.I0 + tau / (m.motor.N * m.motor.kt), rtol=1e-12, atol=1e-15)
    assert_allclose(out_of(p, "gear_loss"), 0.0, atol=1e-12)
    assert_allclose(out_of(p, "dissipated"), 0.0, atol=1e-12)
    assert abs(np.mean(tau)) < 1e-3 * np.mean(np.abs(tau))  # node mean at 120 nodes: 4e-4 measured


def test_the_mode_and_its_harmonics(model):
    """sqrt(k a^2 / 2 I): 37 Hz at r1 = 0.8 mm, k = 20 N/mm and the test rod's
    4.6e-7 kg m^2 (issue 14's figure); a crank harmonic within 15 % flags it."""
    f = model.with_(I_wing=4.6e-4).mode_frequency(1.6)
    assert f == pytest.approx(np.sqrt(20 * 1.6**2 / (2 * 4.6e-4)) / (2 * np.pi))
    assert 36 < f < 38
    assert resonance(37.0, 12.0) == [3]  # 36 Hz
    assert resonance(37.0, 10.0) == [4]  # 40 Hz is 8 % off; 30 Hz 19 %
    assert resonance(37.0, 7.0) == []  # 28 Hz, 24 % off


def test_the_mode_is_the_dynamics_own_stiffness_with_one_loop_taut(model):
    """mode_frequency's sqrt(k a^2 / 2 I) against the equations of motion: at a
    state with the left loop 50 um stretched and the right one slack, the
    wing's stiffness -d(beta'')/d(beta) (central differences of the mechanics'
    acceleration) gives the mode (a = 2 r1 for a circle)."""
    from scipy.optimize import brentq

    circle = CircleRoller(Design(1.7, 0.8, 1.9, 10.15, 34.7))
    m = model.lossless().with_(s0=0.0)
    a, b = ca.SX.sym("a"), ca.SX.sym("b")
    mech = mechanics(circle, m, a, b, 0.0, 0.0)
    f = ca.Function("f", [a, b], [mech["accel"], *circle.stretches(a, b, m.s0)])
    beta = brentq(lambda x: float(f(0.3, x)[1]) - 0.05, -2.0, 2.0, xtol=1e-15)  # left loop 50 um
    assert float(f(0.3, beta)[2]) < -0.05  # the right one slack
    h = 1e-7  # rad: 0.16 um of stretch, well inside the taut branch
    stiffness = -(float(f(0.3, beta + h)[0]) - float(f(0.3, beta - h)[0])) / (2 * h)
    # the slack loop's smooth-max slope (w/2s)^2 ~ 1e-5 and the taut one's 1 - 1e-5: within 1e-4
    assert np.sqrt(stiffness) / (2 * np.pi) == pytest.approx(m.mode_frequency(2 * 0.8), rel=1e-4)
