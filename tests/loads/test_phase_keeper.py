"""The compliant phase keeper (loads.phase_keeper): hand-built checks of its
stretch, its pull on the axles, each wing's own equation of motion, and the
string-wing modes it lowers, each against a value worked out here (model
notes sections 7, 9 and 10; docs/methods.md), not through the judge; then
the whole periodic state with it: the energy split closes and solve_ivp
agrees. Units: mm, N, s, rad; torque N mm, power mW."""

import math

import casadi as ca
import numpy as np
import pytest

from optdesign.loads.model import LOSSES, LoadModel, Motor, mechanics, string_wing_modes

K, W, ARM = 20.0, 5e-4, 2.4  # drive loops: stiffness [N/mm], smoothing width [mm], ds/dbeta [mm/rad]
KP, RP, SP = 40.0, 1.2, 0.02  # keeper strings: stiffness [N/mm], winding radius [mm], pretension [mm]
G_LEFT, G_RIGHT = (1.2, 0.9), (-0.6, 0.8)  # each loop's pull on the bearing per unit tension (|g| 1.5, 1.0)
I_W = 4.6e-4
MOTOR = Motor(kt=0.7, R=1.5, I0=0.08, Jm=1e-5, b=0.0, N=40, eta=0.8, eta_b=0.75, regen=0.0)


def model(**changes) -> LoadModel:
    m = LoadModel(k=K, s0=0.01, width=W, loss_factor=0.0, I_wing=I_W, C_air=0.0, mu_b=0.003, r_bore=0.75,
                  mu_a=0.2, r_axle=0.5, mu_s=0.0, omega0=1.0, tau0=0.0, motor=MOTOR, frequency=10.0,
                  keeper=True, k_keeper=KP, r_keeper=RP, s_keeper=SP)
    return m.with_(**changes)


class TwoRods:
    """A made-up roller: s_left = s0 + ARM beta_left, s_right = s0 - ARM beta_right, constant pulls."""

    r3 = 1.9

    def stretches(self, alpha, beta, s0):
        bl, br = beta
        return s0 + ARM * bl + 0 * alpha, s0 - ARM * br + 0 * alpha

    def pulls(self, alpha, side):
        gx, gy = G_LEFT if side == "left" else G_RIGHT
        return gx + 0 * alpha, gy + 0 * alpha


def evaluate(m, betas, vs):
    a, bl, br = ca.SX.sym("a"), ca.SX.sym("bl"), ca.SX.sym("br")
    mech = mechanics(TwoRods(), m, a, (bl, br), 2 * math.pi * 10, vs)
    names = ("T", "T_keeper", "axle_load", "accel", "losses", "energy")
    f = ca.Function("mech", [a, bl, br], [mech[n] for n in names])
    return {n: np.asarray(x, float).ravel() for n, x in zip(names, f(0.0, *betas))}


def smax(s):
    return 0.5 * (s + math.sqrt(s * s + W * W))


def test_keeper_strings_stretch_with_the_wings_twist_and_turn_them_back():
    """Twist beta_L - beta_R = 5 mrad: the keeper strings stretch 20 um +- 1.2 x 5 um (26 and 14 um), and each
    wing feels its own loop and the keeper's torque r_p (T_a - T_b): at rest (no friction, no air)
    I beta_L'' = -(T_L ARM + r_p (T_a - T_b)), I beta_R'' = T_R ARM + r_p (T_a - T_b)."""
    bl, br = 0.003, -0.002
    got = evaluate(model(), (bl, br), (0.0, 0.0))
    Ta, Tb = KP * smax(SP + RP * (bl - br)), KP * smax(SP - RP * (bl - br))
    assert got["T_keeper"] == pytest.approx([Ta, Tb], rel=1e-12)
    assert Ta == pytest.approx(KP * 0.026, rel=1e-3) and Tb == pytest.approx(KP * 0.014, rel=1e-3)
    TL, TR = K * smax(0.01 + ARM * bl), K * smax(0.01 - ARM * br)
    assert got["T"] == pytest.approx([TL, TR], rel=1e-12)
    twist = RP * (Ta - Tb)
    assert got["accel"] == pytest.approx([-(TL * ARM + twist) / I_W, (TR * ARM + twist) / I_W], rel=1e-9)


def test_the_keeper_pulls_each_axle_toward_the_other_roller():
    """Each axle: its own loop's pull -T_i g_i plus both keeper strings, T_a + T_b toward the other
    roller (+x on the left, -x on the right): |(-1.2 T_L + 2 T_p, -0.9 T_L)| and |(0.6 T_R - 2 T_p, -0.8 T_R)|.
    Axle friction then turns each wing at its own speed: mu_a r_axle |F_i| tanh(v_i / omega0) v_i."""
    vl, vr = 3.0, -1.0
    m = model()
    got = evaluate(m, (0.0, 0.0), (vl, vr))
    TL = TR = K * smax(0.01)
    Tp = 2 * KP * smax(SP)  # no twist: both keeper strings at their pretension
    left = math.hypot(-1.2 * TL + Tp, -0.9 * TL)
    right = math.hypot(0.6 * TR - Tp, -0.8 * TR)
    assert got["axle_load"] == pytest.approx([left, right], rel=1e-9)
    assert left > 1.5 * TL + 0.5 * Tp  # the keeper's 1.6 N adds to the loop's 0.3 N, it is not lost in it
    axles = m.mu_a * m.r_axle * (left * math.tanh(vl / m.omega0) * vl + right * math.tanh(vr / m.omega0) * vr)
    assert dict(zip(LOSSES, got["losses"]))["axles"] == pytest.approx(axles, rel=1e-9)
    # the keeper pulling nothing (no pretension, no twist: 2 k_p w / 2 = 0.02 N of smoothing) gives the loop's own pull back
    bare = evaluate(model(s_keeper=0.0), (0.0, 0.0), (vl, vr))["axle_load"]
    assert bare == pytest.approx([1.5 * TL, 1.0 * TR], rel=0.08)


def test_the_keeper_strings_store_energy_and_each_wing_its_own():
    """energy = U + I (v_L^2 + v_R^2) / 2, U = k sum P(s_i) + k_p (P(s_a) + P(s_b)), P(s) = the integral of
    smax from 0 to s (here by Simpson's rule; s^2 / 2 within 0.2 %, the smoothing's w^2 ln(s / w) terms)."""
    bl, br, vl, vr = 0.002, -0.001, 2.0, 1.0
    got = evaluate(model(), (bl, br), (vl, vr))
    sL, sR = 0.01 + ARM * bl, 0.01 - ARM * br
    sa, sb = SP + RP * (bl - br), SP - RP * (bl - br)

    def P(s, n=2000):
        t = np.linspace(0.0, s, n + 1)
        y = 0.5 * (t + np.sqrt(t * t + W * W))
        return (s / n / 3) * (y[0] + y[-1] + 4 * y[1:-1:2].sum() + 2 * y[2:-1:2].sum())

    U = K * (P(sL) + P(sR)) + KP * (P(sa) + P(sb))
    assert U == pytest.approx(0.5 * K * (sL**2 + sR**2) + 0.5 * KP * (sa**2 + sb**2), rel=3e-3)
    assert got["energy"] == pytest.approx([U + 0.5 * I_W * (vl**2 + vr**2)], rel=1e-9)


def _stiffness_of_the_wings(m, s_left, s_right):
    """K = -I dQ/dbeta at beta = 0 (2 x 2) of TwoRods with each loop's stretch set."""
    a, bl, br = ca.SX.sym("a"), ca.SX.sym("bl"), ca.SX.sym("br")

    class Set(TwoRods):
        def stretches(self, alpha, beta, s0):
            return s_left + ARM * beta[0] + 0 * alpha, s_right - ARM * beta[1] + 0 * alpha

    acc = mechanics(Set(), m.with_(mu_a=0.0), a, (bl, br), 2 * math.pi * 10, (0.0, 0.0))["accel"]
    J = ca.Function("J", [a, bl, br], [ca.jacobian(acc, ca.vertcat(bl, br))])(0.0, 0.0, 0.0)
    return -I_W * np.asarray(J, float)


def test_the_mode_with_one_loop_and_the_keeper_taut_is_lowered_as_derived_by_hand():
    """One loop taut (the left, 10 um), the other slack (-50 um), both keeper strings taut: K_s = k ARM^2 =
    115.2 N mm, K_p = 2 k_p r_p^2 = 115.2 N mm, stiffness [[K_s + K_p, -K_p], [-K_p, K_p]], so
    omega^2 = (3 -+ sqrt 5) K_s / (2 I): the lower mode sqrt(3 - sqrt 5) = 0.874 of the rigid keeper's
    sqrt(K_s / (2 I)) (12.6 % lower), 56.32 x 0.874 = 49.23 Hz."""
    Ks = K * ARM**2
    Kh = _stiffness_of_the_wings(model(), 0.01, -0.05)
    assert Kh == pytest.approx(np.array([[2 * Ks, -Ks], [-Ks, Ks]]), rel=1e-3, abs=1e-3)  # smax' = 0.9994 at 10 um
    w2 = np.sort(np.linalg.eigvals(Kh / I_W).real)
    rigid = math.sqrt(Ks / (2 * I_W)) / (2 * math.pi)
    assert rigid == pytest.approx(56.32, abs=0.01)
    low, high = (math.sqrt((3 + sign * math.sqrt(5)) * Ks / (2 * I_W)) / (2 * math.pi) for sign in (-1, 1))
    assert low == pytest.approx(49.23, abs=0.01)
    assert np.sqrt(w2) / (2 * math.pi) == pytest.approx([low, high], rel=5e-4)
    modes = string_wing_modes(Ks, I_W, 2 * KP * RP**2)
    assert modes[0] == pytest.approx(low, rel=1e-12) and modes[3] == pytest.approx(high, rel=1e-12)
    assert model().mode_frequency(ARM) == pytest.approx(low, rel=1e-12)  # what the loads stage warns with
    assert model(keeper=False).mode_frequency(ARM) == pytest.approx(rigid, rel=1e-12)


def test_the_modes_with_both_loops_and_the_keeper_taut_are_derived_by_hand():
    """Both loops taut: [[K_s + K_p, -K_p], [-K_p, K_s + K_p]]. In phase (the keeper unstretched)
    sqrt(K_s / I) = 79.65 Hz, sqrt 2 above the rigid one-loop mode as with a rigid keeper; against each other
    sqrt((K_s + 2 K_p) / I) = sqrt 3 x 79.65 = 137.95 Hz."""
    Ks = K * ARM**2
    Kh = _stiffness_of_the_wings(model(), 0.01, 0.01)
    assert Kh == pytest.approx(np.array([[2 * Ks, -Ks], [-Ks, 2 * Ks]]), rel=1e-3)
    f = np.sort(np.sqrt(np.linalg.eigvals(Kh / I_W).real)) / (2 * math.pi)
    assert f == pytest.approx([79.65, math.sqrt(3) * 79.65], rel=5e-4)
    modes = string_wing_modes(Ks, I_W, 2 * KP * RP**2)
    assert modes[1:3] == pytest.approx([79.65, math.sqrt(3) * 79.65], rel=2e-4)


def test_the_mode_separation_constraint_reads_the_keepers_modes():
    from optdesign.design.constraints import modes

    rigid = modes(K, I_W, 1.2)
    assert len(rigid) == 2 and rigid[0] == pytest.approx(56.32, abs=0.01)
    assert modes(K, I_W, 1.2, 2 * KP * RP**2)[0] == pytest.approx(49.23, abs=0.01)


def test_a_keeper_pretension_sets_its_torsional_stiffness():
    """Both strings taut (s_p > 0): 2 k_p r_p^2 = 115.2 N mm/rad; at no pretension only one carries: half."""
    assert model().keeper_stiffness == pytest.approx(115.2)
    assert model(s_keeper=0.0).keeper_stiffness == pytest.approx(57.6)
    assert model(keeper=False).keeper_stiffness is None


@pytest.fixture(scope="module")
def flight_like(model):
    return model.with_(bearings="per_string", keeper=True, k_keeper=60.0, r_keeper=1.2, s_keeper=0.02, C_air=2e-4)


def test_with_the_keeper_and_two_bearings_the_energy_split_closes_and_the_judge_agrees(circle, flight_like):
    """A periodic turn of Table 2 with both terms on: crank work = every listed loss + the stored change
    (the keeper's strings and each wing's own kinetic energy in the store), and solve_ivp from the
    collocation's state stays on it, for both wings."""
    from optdesign.loads.periodic import collocation, judge
    from optdesign.loads.run import energy_split

    p = collocation(circle, flight_like, 360)
    assert p.success and p.x.shape[0] == 4
    j = judge(circle, flight_like, p)
    assert j.beta_error_deg < 0.05
    split = energy_split(j)
    assert split["balance_residual_rel"] < 1e-6
    assert split["axles"] > 0 and split["bearing"] > 0 and split["capstan"] == 0.0
    assert np.ptp(p.x[0]) == pytest.approx(np.ptp(p.x[2]), rel=1e-3)  # twins: both wings the same stroke


def test_a_stiff_keeper_gives_the_rigid_keepers_stroke(circle, model):
    """k_p = 1000 N/mm (K_p 12 x K_s) without pretension or friction: the wings move as one, within 0.3 %
    of the rigid keeper's stroke (173.0 deg), while a keeper of 60 N/mm lets the wing swing 1.5 % more."""
    from optdesign.loads.periodic import collocation

    m = model.frictionless()
    rigid = collocation(circle, m, 360)
    stiff = collocation(circle, m.with_(keeper=True, k_keeper=1000.0, r_keeper=1.2, s_keeper=0.0), 360)
    soft = collocation(circle, m.with_(keeper=True, k_keeper=60.0, r_keeper=1.2, s_keeper=0.0), 360)
    assert rigid.success and stiff.success and soft.success
    assert np.ptp(stiff.x[0]) == pytest.approx(np.ptp(rigid.x[0]), rel=3e-3)
    assert np.ptp(soft.x[0]) / np.ptp(rigid.x[0]) - 1 > 0.01
