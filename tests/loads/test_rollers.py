"""The rollers behind the loads model (loads/rollers.py), on hand-known cases:
a Fourier series of a known function, and a cam that is a circle, whose
forward-simulator series must be the closure model's circle (model notes,
section 7: for a circle a = 2 r1 and b = 0 exactly)."""

import casadi as ca
import numpy as np
import pytest

from optdesign.geometry.support import FourierSupport
from optdesign.loads.model import JET, PER_SIDE, jets
from optdesign.loads.rollers import CamRoller, CircleRoller, FourierSeries, pull_of
from optdesign.model import Design
from optdesign.model.kinematics import crank_grid

TABLE2 = Design(r0=1.7, r1=1.2, r3=1.9, d=10.15, L=34.7)
ALPHA = np.array([0.2, 1.1, 2.5, 4.0, 5.9])


def known(a):
    return 1.0 + 2.0 * np.cos(a) - 3.0 * np.sin(2 * a) + 0.5 * np.cos(5 * a)


def test_fourier_series_of_a_known_function():
    fs = FourierSeries.fit(known(crank_grid(64)), 8)
    assert fs.c.size == 9 and fs.s.size == 9
    want_c, want_s = np.zeros(9), np.zeros(9)
    want_c[[0, 1, 5]], want_s[2] = [1.0, 2.0, 0.5], -3.0
    assert np.allclose(fs.c, want_c, atol=1e-12) and np.allclose(fs.s, want_s, atol=1e-12)
    assert np.allclose(fs.values(ALPHA), known(ALPHA), atol=1e-12)
    # by the recurrence, on numbers and on CasADi symbols
    assert np.allclose([fs(a) for a in ALPHA], known(ALPHA), atol=1e-12)
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], [fs(x)])
    assert np.allclose([float(f(a)) for a in ALPHA], known(ALPHA), atol=1e-12)
    d = fs.derivative()
    assert np.allclose(d.values(ALPHA), -2 * np.sin(ALPHA) - 6 * np.cos(2 * ALPHA) - 2.5 * np.sin(5 * ALPHA), atol=1e-12)


def test_fourier_fit_keeps_at_most_its_harmonics_and_below_nyquist():
    fs = FourierSeries.fit(known(crank_grid(64)), 3)  # the 5th harmonic dropped
    assert fs.c.size == 4
    a = ALPHA
    assert np.allclose(fs.values(a), 1.0 + 2.0 * np.cos(a) - 3.0 * np.sin(2 * a), atol=1e-12)
    assert FourierSeries.fit(np.ones(16), 100).c.size == 8  # 16 samples: harmonics 1..7
    assert float(FourierSeries.fit(np.full(16, 2.5), 0)(0.7)) == pytest.approx(2.5)  # the mean alone


def test_pull_of_two_strands():
    # per unit tension each strand pulls its bearing by (-sin psi, cos psi): psi = 0 and 90 deg
    assert np.allclose(pull_of(0.0, np.pi / 2), (-1.0, 1.0))
    assert np.allclose(pull_of(np.pi / 6, np.pi / 6), (-1.0, np.sqrt(3.0)))


@pytest.fixture  # each test's own (0.3 s): mutmut's coverage sees a module fixture's calls in its first reader only
def rollers():
    circle_cam = FourierSupport(np.array([TABLE2.r1, 0.0]), np.array([0.0, 0.0]))
    return CircleRoller(TABLE2), CamRoller(circle_cam, TABLE2, TABLE2.L)


@pytest.mark.parametrize("side", ["left", "right"])
def test_a_cam_that_is_a_circle_is_the_circle(rollers, side):
    circle, cam = rollers
    th_c, a_c, b_c = circle.taut(ALPHA, side)
    th, a, b = cam.taut(ALPHA, side)
    assert a_c == pytest.approx(2 * TABLE2.r1) and b_c == 0.0
    assert np.allclose(a, 2 * TABLE2.r1, atol=1e-6) and np.allclose(b, 0.0, atol=1e-4)
    assert np.allclose(th, th_c, atol=1e-8)
    assert np.allclose(cam.pulls(ALPHA, side), circle.pulls(ALPHA, side), atol=1e-8)
    assert cam.theta0[side] == pytest.approx(circle.theta0[side], abs=1e-6)  # their grids: 1440 and the judge's


def test_circle_and_cam_share_arm_stroke_and_bearing(rollers):
    circle, cam = rollers
    assert circle.lever_arm() == pytest.approx(2 * TABLE2.r1) and cam.lever_arm() == pytest.approx(2 * TABLE2.r1, rel=1e-6)
    assert cam.kinematic_stroke == pytest.approx(circle.kinematic_stroke, abs=1e-6)
    assert circle.r3 == cam.r3 == TABLE2.r3
    assert circle.kinematic_stroke == pytest.approx(np.radians(160.0), abs=np.radians(3.0))  # Table 2: about 160 deg


def test_stretch_is_the_arm_times_the_turn_past_taut(rollers):
    """s = s0 + a (theta - theta_taut): the phase keeper turns the left roller by -beta, the right by +beta."""
    circle, _ = rollers
    th, _, _ = circle.taut(1.1, "left")
    assert circle.stretch(1.1, th + 0.01, "left", 0.002) == pytest.approx(0.002 + 2 * TABLE2.r1 * 0.01)
    assert circle.roller_angle(0.3, "left") == pytest.approx(circle.theta0["left"] - 0.3)
    assert circle.roller_angle(0.3, "right") == pytest.approx(circle.theta0["right"] + 0.3)
    sl, sr = circle.stretches(1.1, 0.3, 0.002)
    for side, s in (("left", sl), ("right", sr)):
        t, _, _ = circle.taut(1.1, side)
        assert s == pytest.approx(0.002 + 2 * TABLE2.r1 * (circle.roller_angle(0.3, side) - t))


def test_cam_jet_is_the_circle_jet(rollers):
    """The cam's numeric jet (series and their exact derivatives) against the
    circle's CasADi jet: both sides' taut angle, a, b, pulls with their slopes, theta0, r3."""
    circle, cam = rollers
    jc, jm = np.asarray(jets(circle, ALPHA)), np.asarray(jets(cam, ALPHA))
    assert jc.shape == jm.shape == (JET, ALPHA.size)
    b_rows = [2 * 2 + 0, 2 * 2 + 1, PER_SIDE + 4, PER_SIDE + 5]  # b and its slope: the cam's comes from a difference
    rest = [i for i in range(JET) if i not in b_rows]
    assert np.allclose(jm[rest], jc[rest], atol=1e-6)
    assert np.allclose(jm[b_rows], 0.0, atol=1e-3)


def test_exact_stretch_is_the_length_past_taut(rollers):
    _, cam = rollers
    from optdesign.cam.simulate import solve_taut

    x = solve_taut(cam.profile, ALPHA, "left", TABLE2.r0, TABLE2.r3, TABLE2.d, TABLE2.L)
    assert np.allclose(cam.exact_stretch(ALPHA, x[0], "left", x), 0.0, atol=1e-10)
    s = cam.exact_stretch(ALPHA, x[0] + 0.01, "left", x, s0=0.003)
    assert np.allclose(s, 0.003 + 2 * TABLE2.r1 * 0.01, atol=1e-8)


def test_a_circle_written_in_symbols_is_the_same_circle(rollers):
    """The design NLP's roller: r0, r1, r3, d, L as CasADi symbols, evaluated at Table 2."""
    circle, _ = rollers
    q = ca.SX.sym("q", 5)
    sym = CircleRoller(TABLE2, p=q)
    a = ca.SX.sym("a")
    for side in ("left", "right"):
        f = ca.Function("f", [a, q], [ca.vertcat(*sym.taut(a, side), *sym.pulls(a, side), sym.r3)])
        got = np.asarray(f(1.1, TABLE2.as_vector())).ravel()
        want = [*circle.taut(1.1, side), *circle.pulls(1.1, side), TABLE2.r3]
        assert np.allclose(got, np.asarray(want, float), atol=1e-12)


def test_a_cams_stretch_is_the_forward_simulators_to_second_order():
    """An oval cam (2nd harmonic): s0 + a D + b D^2 / 2 against the forward simulator's length
    residual D = 0.05 rad past taut; the quadratic term is 10-100 times the miss."""
    from optdesign.cam.simulate import solve_taut

    oval = FourierSupport(np.array([TABLE2.r1, 0.0, 0.06]), np.array([0.0, 0.0, 0.03]))
    cam = CamRoller(oval, TABLE2, TABLE2.L)
    x = solve_taut(oval, ALPHA, "left", TABLE2.r0, TABLE2.r3, TABLE2.d, TABLE2.L)
    th, a, b = cam.taut(ALPHA, "left")
    assert np.allclose(th, x[0], atol=1e-6)
    D = 0.05
    exact = cam.exact_stretch(ALPHA, x[0] + D, "left", x)
    quad = 0.5 * np.asarray(b) * D * D
    miss = exact - (np.asarray(a) * D + quad)
    assert np.max(np.abs(miss)) < 0.1 * np.max(np.abs(quad))
    assert np.max(np.abs(quad)) > 1e-5  # the oval's b is not zero
