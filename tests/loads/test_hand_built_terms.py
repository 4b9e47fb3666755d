"""One small hand-built check per loads term (issue 27, claims that no test
could fail): a made-up roller whose stretches and pulls are simple numbers,
and each figure of loads.model.mechanics, the gear and the motor against a
value worked out here from the model notes (section 7 and 9), not through
the judge. Units: mm, N, s, rad, A; torque N mm, power mW."""

import math

import casadi as ca
import numpy as np
import pytest

from optdesign.loads.model import LOSSES, LoadModel, Motor, crank_accel, gear_crank_torque, gear_motor_torque, mechanics, motor_current

K, W, ARM = 20.0, 5e-4, 2.4  # stiffness [N/mm], smoothing width [mm], ds/dbeta of each loop [mm/rad]
G_LEFT, G_RIGHT = (1.2, 0.9), (-0.6, 0.8)  # each loop's pull on the bearing per unit tension: |g| 1.5 and 1.0
MOTOR = Motor(kt=0.7, R=1.5, I0=0.08, Jm=1e-5, b=0.0, N=40, eta=0.8, eta_b=0.75, regen=0.0)


def model(**changes) -> LoadModel:
    m = LoadModel(k=K, s0=0.01, width=W, loss_factor=0.026, I_wing=4.6e-4, C_air=1.0e-5, mu_b=0.003,
                  r_bore=0.75, mu_a=0.2, r_axle=0.5, mu_s=0.0, omega0=1.0, tau0=0.1, motor=MOTOR, frequency=10.0)
    return m.with_(**changes)


class Rods:
    """A made-up roller: s_left = s0 + ARM beta, s_right = s0 - ARM beta, constant pulls."""

    r3 = 1.9

    def stretches(self, alpha, beta, s0):
        return s0 + ARM * beta + 0 * alpha, s0 - ARM * beta + 0 * alpha

    def pulls(self, alpha, side):
        gx, gy = G_LEFT if side == "left" else G_RIGHT
        return gx + 0 * alpha, gy + 0 * alpha


def evaluate(m: LoadModel, beta=0.0, omega=2 * math.pi * 10, v=1.0) -> dict:
    a, b = ca.SX.sym("a"), ca.SX.sym("b")
    mech = mechanics(Rods(), m, a, b, omega, v)
    names = ("T", "T_el", "bearing_load", "axle_load", "losses", "tau_crank", "dissipated")
    f = ca.Function("mech", [a, b], [mech[n] for n in names])
    return {n: np.asarray(x, float).ravel() for n, x in zip(names, f(0.0, beta))}


def smax(s, w=W):
    """max(s, 0) smoothed over w, as the model notes define it."""
    return 0.5 * (s + math.sqrt(s * s + w * w))


def taut_tensions(m, v=1.0):
    """Elastic tension k smax(s), plus the damping c ds/dt switched on with the string (smax'(s) = 0.9994
    here; z = 5 %: the cut F(z) = 1 + z within 1e-4 of the tension, 1e-3 of the damping)."""
    c = m.loss_factor * m.k / (2 * 2 * math.pi * m.frequency)  # loss factor at twice the crank frequency
    on = 0.5 * (1 + m.s0 / math.hypot(m.s0, W))
    el = K * smax(m.s0)
    return el + on * c * ARM * v, el - on * c * ARM * v, el


def test_stretch_and_damping_while_taut():
    m = model()
    got = evaluate(m)
    left, right, el = taut_tensions(m)
    assert got["T_el"] == pytest.approx([el, el], rel=1e-9)
    assert got["T"] == pytest.approx([left, right], rel=2e-4)
    assert abs(left - el) > 0.04 * el  # the damping is 5 % of the tension here: the check sees it


def test_no_damping_force_while_slack():
    """A slack loop (s = -50 um, 100 widths) carries neither stretch nor damping, however fast it moves."""
    m = model(s0=-0.05)
    got = evaluate(m, v=1.0)
    assert np.all(got["T"] >= 0) and np.all(got["T"] < 1e-4), got["T"]  # k w^2 / (4 |s|) = 2.5e-5 N


def test_bearing_load_is_the_vector_resultant_of_the_full_tensions():
    """|T_L g_L + T_R g_R|, the damping included (the elastic tensions alone are 5 % off)."""
    m = model()
    left, right, _ = taut_tensions(m)
    F = (left * G_LEFT[0] + right * G_RIGHT[0], left * G_LEFT[1] + right * G_RIGHT[1])
    assert evaluate(m)["bearing_load"] == pytest.approx([math.hypot(*F)], rel=2e-4)


def test_each_axle_carries_its_own_loops_pull():
    m = model()
    left, right, _ = taut_tensions(m)
    assert evaluate(m)["axle_load"] == pytest.approx([1.5 * left, 1.0 * right], rel=2e-4)


def test_each_loss_is_the_power_of_its_term():
    """The energy split lists every loss: each is its term's power at this state, and together the dissipation."""
    m = model()
    omega, v = 2 * math.pi * 10, 1.0
    got = evaluate(m, omega=omega, v=v)
    left, right, el = taut_tensions(m)
    F = math.hypot(left * G_LEFT[0] + right * G_RIGHT[0], left * G_LEFT[1] + right * G_RIGHT[1])
    expected = {
        "hysteresis": (left - el) * ARM * v + (right - el) * (-ARM * v),  # damping force times stretch rate
        "bearing": m.mu_b * m.r_bore * F * math.tanh(omega / m.omega0) * omega,  # races at the crank's speed
        "axles": m.mu_a * m.r_axle * (1.5 * left + 1.0 * right) * math.tanh(v / m.omega0) * v,
        "capstan": 0.0,  # mu_s = 0 (and constant pulls: nothing slides)
        "crank_drag": m.tau0 * math.tanh(omega / m.omega0) * omega,
        "air": 2 * m.C_air * v * abs(v) * v,  # both wings
    }
    assert tuple(expected) == LOSSES
    assert got["losses"][0] == pytest.approx(expected["hysteresis"], rel=2e-3)  # the cut's z^2, of the damping
    assert got["losses"][1:] == pytest.approx(list(expected.values())[1:], rel=5e-4, abs=1e-12)
    assert got["dissipated"] == pytest.approx([sum(expected.values())], rel=5e-4)


@pytest.mark.parametrize("tau, motor_side", [(10.0, 10.0 / 0.8 / 40), (-10.0, -10.0 * 0.75 / 40)])
def test_the_gear_loses_forward_and_backward_by_its_own_efficiency(tau, motor_side):
    """Forward (the motor drives): tau / (eta N); backward (the wing drives): tau eta_b / N."""
    assert float(gear_motor_torque(MOTOR, tau)) == pytest.approx(motor_side, rel=1e-6)
    # and back: the crank torque of a motor torque is N eta tau_m forward, N tau_m / eta_b backward
    assert float(gear_crank_torque(MOTOR, motor_side)) == pytest.approx(tau, rel=1e-6)


@pytest.mark.parametrize("tau, current", [(10.0, 0.08 + 10.0 / 0.8 / 40 / 0.7), (-10.0, 0.0)])
def test_the_current_of_a_set_frequency_is_clamped_at_zero(tau, current):
    """i = I0 + tau_m / kt (b = 0); a supply that sinks no current gives max(i, 0): -10 N mm would be -0.19 A."""
    i, _ = motor_current(model(), 2 * math.pi * 10, tau)
    assert float(i) == pytest.approx(current, abs=1e-6)


def test_under_a_voltage_drive_the_motor_torque_follows_the_clamped_current():
    """Back-EMF 2 V against a 1 V supply: the current would be -0.67 A, but the supply sinks
    none, so i = 0 and the motor gives kt (0 - I0) = -0.056 N mm, -2.99 N mm at the crank
    (backward through the gear: N tau_m / eta_b), not the -27.9 N mm that -0.67 A would brake with."""
    m = model(drive="voltage", voltage=1.0)
    omega = 2.0 / (1e-3 * MOTOR.kt * MOTOR.N)
    wdot, i, _ = crank_accel(m, omega, 0.0)
    assert float(i) == pytest.approx(0.0, abs=1e-6)
    crank = MOTOR.N * (MOTOR.kt * (0.0 - MOTOR.I0)) / MOTOR.eta_b
    assert float(wdot) * MOTOR.N**2 * MOTOR.eta * MOTOR.Jm == pytest.approx(crank, rel=1e-4)


def test_the_string_wing_mode_of_a_circle_uses_its_lever_arm_of_2_r1():
    """A loop around a circle of radius r1 pays out r1 per radian on each of its two strands: 2 r1.
    At ye2023's r1 = 1.2 mm, k = 20 N/mm and I_w = 4.6e-4 N mm s^2: sqrt(k (2.4)^2 / (2 I_w)) / 2 pi = 56.3 Hz."""
    from optdesign.loads.rollers import CircleRoller
    from optdesign.model import Design

    roller = CircleRoller(Design(1.7, 1.2, 1.9, 10.15, 34.7))
    assert roller.lever_arm() == pytest.approx(2.4)
    b = ca.SX.sym("b")
    sl, sr = roller.stretches(0.3, b, 0.0)
    assert [abs(float(ca.Function("d", [b], [ca.jacobian(s, b)])(0.0))) for s in (sl, sr)] == pytest.approx([2.4, 2.4])
    assert model(I_wing=4.6e-4).mode_frequency(roller.lever_arm()) == pytest.approx(56.32, abs=0.01)


def test_the_energy_split_balances_only_with_every_loss():
    """A turn whose crank work is 10 mJ: 9 mJ lost over the six losses and 1 mJ stored closes exactly;
    a split that drops one loss leaves its share as the residual (0.11 on ye2023)."""
    from types import SimpleNamespace

    from optdesign.loads.run import energy_split

    losses = {"hysteresis": 4.0, "bearing": 1.0, "axles": 2.0, "capstan": 0.5, "crank_drag": 1.0, "air": 0.5}
    j = SimpleNamespace(work=10.0, energy_change=1.0, losses={**losses, "gear": 3.0})
    split = energy_split(j)
    assert split["balance_residual_rel"] == pytest.approx(0.0, abs=1e-12)
    assert {name: split[name] for name in losses} == losses and split["gear"] == 3.0
