"""Hand-built checks of the loads terms that need the pulls to turn with the
crank (the bearing races' relative speed, the capstan's sliding) and of the
motor's viscous loss and gear loss (model notes, section 9; loads/model.py's
docstring). A made-up roller, values worked out here. Units: mm, N, s, rad, A;
torque N mm, power mW."""

import math

import casadi as ca
import numpy as np
import pytest

from optdesign.loads.model import LOSSES, LoadModel, Motor, crank_accel, mechanics, motor_current

K, W, S0 = 20.0, 5e-4, 0.01  # stiffness [N/mm], smoothing width [mm], both loops' stretch [mm]
P_LEFT, P_RIGHT = 0.4, -0.2  # d(angle of g)/dalpha of each loop's pull
A_LEFT, A_RIGHT, G_LEFT, G_RIGHT = 0.3, 2.0, 1.5, 1.0  # the pulls' angles at alpha = 0 and their sizes
R3 = 1.9
MOTOR = Motor(kt=0.7, R=1.5, I0=0.08, Jm=1e-5, b=2e-4, N=40, eta=0.8, eta_b=0.75, regen=0.0)


class Turning:
    """s_left = s_right = s0 (no stretch rate at rest); each loop's pull of size G turns at rate P with the crank."""

    r3 = R3

    def stretches(self, alpha, beta, s0):
        return s0 + 0 * alpha + 0 * beta, s0 + 0 * alpha + 0 * beta

    def pulls(self, alpha, side):
        g, a0, p = (G_LEFT, A_LEFT, P_LEFT) if side == "left" else (G_RIGHT, A_RIGHT, P_RIGHT)
        return g * ca.cos(a0 + p * alpha), g * ca.sin(a0 + p * alpha)


def model(**changes) -> LoadModel:
    m = LoadModel(k=K, s0=S0, width=W, loss_factor=0.026, I_wing=4.6e-4, C_air=0.0, mu_b=0.003, r_bore=0.75,
                  mu_a=0.2, r_axle=0.5, mu_s=0.1, omega0=100.0, tau0=0.0, motor=MOTOR, frequency=10.0)
    return m.with_(**changes)


def evaluate(m, omega):
    a, b = ca.SX.sym("a"), ca.SX.sym("b")
    mech = mechanics(Turning(), m, a, b, omega, 0.0)
    names = ("T", "bearing_load", "losses", "tau_crank")
    f = ca.Function("mech", [a, b], [mech[n] for n in names])
    return {n: np.asarray(x, float).ravel() for n, x in zip(names, f(0.0, 0.0))}


@pytest.mark.parametrize("omega", [2 * math.pi * 10, 2 * math.pi * 2])
def test_bearing_and_capstan_follow_the_pulls_turning(omega):
    """omega0 = 100 rad/s keeps each tanh in its linear part, where speed and its inverse differ.
    Bearing: the outer race turns as the mean pull, rho = 1 - (0.4 - 0.2) / 2 = 0.9 of the crank's
    speed relative to the inner. Capstan: each loop slides on the race at r3 |0.4 + 0.2| / 2 per radian."""
    m = model()
    T = K * 0.5 * (S0 + math.hypot(S0, W))  # each loop's elastic tension; no stretch rate, so no damping
    F = math.hypot(T * (G_LEFT * math.cos(A_LEFT) + G_RIGHT * math.cos(A_RIGHT)),
                   T * (G_LEFT * math.sin(A_LEFT) + G_RIGHT * math.sin(A_RIGHT)))
    rho = 1 - 0.5 * (P_LEFT + P_RIGHT)
    sigma = R3 * 0.5 * (P_LEFT - P_RIGHT)
    M_b = m.mu_b * m.r_bore * F * rho * math.tanh(omega * rho / m.omega0)
    M_s = (math.exp(m.mu_s * math.pi) - 1) * 2 * T * sigma * math.tanh(omega * sigma / (R3 * m.omega0))
    got = evaluate(m, omega)
    assert got["T"] == pytest.approx([T, T], rel=1e-12)
    assert got["bearing_load"] == pytest.approx([F], rel=1e-9)
    loss = dict(zip(LOSSES, got["losses"]))
    assert loss["bearing"] == pytest.approx(M_b * omega, rel=1e-9)
    assert loss["capstan"] == pytest.approx(M_s * omega, rel=1e-9)
    assert got["tau_crank"] == pytest.approx([M_b + M_s], rel=1e-9)  # the crank supplies both (no stretch work)


def test_motor_current_with_its_viscous_loss():
    """Set frequency: i = I0 + (tau / (eta N) + b N omega) / kt; the gear loses omega (N tau_m - tau)."""
    omega, tau = 2 * math.pi * 10, 5.0
    i, gear = motor_current(model(), omega, tau)
    tau_m = tau / MOTOR.eta / MOTOR.N
    assert float(i) == pytest.approx(MOTOR.I0 + (tau_m + MOTOR.b * MOTOR.N * omega) / MOTOR.kt, rel=1e-7)
    assert float(gear) == pytest.approx(omega * tau * (1 / MOTOR.eta - 1), rel=1e-6)
    # the rotor's inertia: N Jm omega_dot more motor torque
    i2, _ = motor_current(model(), omega, tau, omega_dot=300.0)
    assert float(i2 - i) == pytest.approx(MOTOR.Jm * MOTOR.N * 300.0 / MOTOR.kt, rel=1e-7)


def test_voltage_drive_current_torque_and_gear_loss():
    """i = (V - kt N omega / 1000) / R; tau_m = kt (i - I0) - b N omega; the crank gets N eta tau_m and the
    gear loses omega N tau_m (1 - eta); what is left over accelerates N^2 eta Jm."""
    omega, V, tau = 2 * math.pi * 10, 6.0, 20.0
    wdot, i, gear = crank_accel(model(drive="voltage", voltage=V), omega, tau)
    want_i = (V - 1e-3 * MOTOR.kt * MOTOR.N * omega) / MOTOR.R
    tau_m = MOTOR.kt * (want_i - MOTOR.I0) - MOTOR.b * MOTOR.N * omega
    assert float(i) == pytest.approx(want_i, rel=1e-7)
    assert float(gear) == pytest.approx(omega * MOTOR.N * tau_m * (1 - MOTOR.eta), rel=1e-6)
    drive = MOTOR.N * MOTOR.eta * tau_m
    assert float(wdot) == pytest.approx((drive - tau) / (MOTOR.N**2 * MOTOR.eta * MOTOR.Jm), rel=1e-6)


@pytest.mark.parametrize("omega", [2 * math.pi * 10, 2 * math.pi * 2])
def test_one_bearing_per_string_carries_its_own_loop_at_its_own_races_speed(omega):
    """bearings: per_string (the article's double-layer bearing). Bearing i carries |T g_i| alone (1.5 T and
    1.0 T here, against the shared one's |T (g_L + g_R)| = 1.31 T), and its outer race turns with its own
    loop's pull: rho_L = 1 - 0.4 = 0.6, rho_R = 1 + 0.2 = 1.2 of the crank's speed. Each race follows its
    own string, so nothing slides on it: no capstan loss although mu_s = 0.1."""
    m = model(bearings="per_string")
    T = K * 0.5 * (S0 + math.hypot(S0, W))
    M_b = sum(m.mu_b * m.r_bore * T * g * rho * math.tanh(omega * rho / m.omega0)
              for g, rho in ((G_LEFT, 1 - P_LEFT), (G_RIGHT, 1 - P_RIGHT)))
    got = evaluate(m, omega)
    loss = dict(zip(LOSSES, got["losses"]))
    assert loss["bearing"] == pytest.approx(M_b * omega, rel=1e-9)
    assert loss["capstan"] == 0.0
    assert got["tau_crank"] == pytest.approx([M_b], rel=1e-9)
    shared = dict(zip(LOSSES, evaluate(model(), omega)["losses"]))["bearing"]
    assert abs(loss["bearing"] / shared - 1) > 0.3  # the check tells the two bearings from the shared one
