import numpy as np
import pytest

from optdesign.cam.simulate import simulate_cam
from optdesign.geometry.support import FourierSupport, fit_support
from optdesign.model import simulate


@pytest.mark.parametrize("r3", [1.9, 0.0])
def test_a_circle_agrees_with_the_closure_model(table2, r3):
    design = table2.with_(r3=r3)
    ck = simulate_cam(FourierSupport.circle(1.2, 6), design)
    k = simulate(design)
    # Measured today: angles 6.2e-15 rad, stroke 1.1e-12 rad, peak 7.3e-8 mm
    # (the simulator's grid extremes against the model's Newton-refined ones).
    np.testing.assert_allclose(ck.theta_left, k.theta_left, rtol=0, atol=2e-14)
    np.testing.assert_allclose(ck.theta_right, k.theta_right, rtol=0, atol=2e-14)
    assert ck.stroke_left == pytest.approx(k.stroke_left, abs=3e-12)
    assert ck.stuck_slack_peak == pytest.approx(k.stuck_slack_peak, abs=2.5e-7)


def test_right_roller_is_the_point_symmetric_copy(table2):
    a = np.zeros(7)
    b = np.zeros(7)
    a[0], a[2], b[3] = 1.2, 0.05, 0.02
    ck = simulate_cam(FourierSupport(a, b), table2, 720)
    # Measured with the numpy Newton: 5.3e-15 rad and 4.4e-15 rad (8.9e-16 with CasADi's).
    np.testing.assert_allclose(ck.theta_right, np.roll(ck.theta_left, 360) + np.pi, rtol=0, atol=2e-14)
    assert ck.stroke_right == pytest.approx(ck.stroke_left, abs=1e-14)


def test_best_lengths_mirrored_shortcut_is_the_two_sided_solve(table2):
    """best_length's search takes a twin's right roller from the left by point
    symmetry (half the Newton work); it must give what solving both gives."""
    from optdesign.cam.simulate import _simulate

    a, b = np.zeros(7), np.zeros(7)
    a[0], a[2], b[3] = 1.2, 0.05, 0.02
    for L in (table2.L, table2.L + 0.4):
        both = _simulate(FourierSupport(a, b), table2, 360, L)
        mirror = _simulate(FourierSupport(a, b), table2, 360, L, mirrored=True)
        np.testing.assert_allclose(mirror.theta_right, both.theta_right, rtol=0, atol=2e-14)
        np.testing.assert_allclose(mirror.arm, both.arm, rtol=0, atol=1e-14)
        assert mirror.stuck_slack_peak == pytest.approx(both.stuck_slack_peak, rel=1e-11)


def test_a_warm_start_reaches_the_cold_solves_state_or_falls_back_to_it(table2):
    """best_length starts Newton from the state at the nearest length it
    tried: that must land where the circle's start lands, and a start too far
    off must not stop the solve (it falls back to the circle)."""
    from optdesign.cam.simulate import solve_taut

    a, b = np.zeros(7), np.zeros(7)
    a[0], a[2], b[3] = 1.2, 0.05, 0.02
    prof = FourierSupport(a, b)
    alpha = np.linspace(0, 2 * np.pi, 360, endpoint=False)
    args = (prof, alpha, "left", table2.r0, table2.r3, table2.d)
    near = solve_taut(*args, table2.L)
    cold = solve_taut(*args, table2.L + 0.05)
    np.testing.assert_allclose(solve_taut(*args, table2.L + 0.05, warm=near), cold, rtol=0, atol=1e-12)
    # the warm start is used: with a homotopy start that cannot work, only it can give the answer
    nowhere = np.full_like(near, np.nan)
    np.testing.assert_allclose(solve_taut(*args, table2.L + 0.05, x0=nowhere, warm=near), cold, rtol=0, atol=1e-12)
    np.testing.assert_allclose(solve_taut(*args, table2.L + 0.05, warm=near + 40.0), cold, rtol=0, atol=1e-12)


def test_a_polyline_circle_simulates_as_the_circle(table2):
    t = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    prof = fit_support(1.2 * np.cos(t), 1.2 * np.sin(t), 24)
    ck = simulate_cam(prof, table2, 720)
    k = simulate(table2, 720)
    # the 720-gon's support function lies within r (1 - cos(pi / 720)) = 1e-5 mm
    # of the circle; the angles differ by 1.5e-5 rad today (bound 3e-5)
    np.testing.assert_allclose(ck.theta_left, k.theta_left, rtol=0, atol=3e-5)


def test_an_eccentric_circle_turns_like_a_circle_about_a_shifted_axis(table2):
    """Closed form check of the contact geometry: shifting a circle by (dx, dy)
    in the roller frame keeps the tangency exact at every node."""
    from optdesign.cam.closure import residuals
    from optdesign.cam.simulate import solve_taut

    prof = FourierSupport.circle(1.2, 3, dx=0.1, dy=-0.05)
    alpha = np.linspace(0, 2 * np.pi, 90, endpoint=False)
    x = solve_taut(prof, alpha, "left", 1.7, 1.9, 10.15, 34.7)
    F = residuals(x, alpha, "left", prof, 1.7, 1.9, 10.15, 34.7)
    assert max(np.max(np.abs(f)) for f in F) < 1e-11


@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize("offset", [(0.1, -0.05), (-0.15, 0.08)])
def test_an_eccentric_circles_loop_rebuilt_by_hand_has_length_L(side, offset):
    """The cam closure against a loop built by hand: an eccentric circle (radius
    R about (dx, dy) in the roller frame) turned by the simulator's theta has
    its centre at C = (cx, 0) + R(theta) (dx, dy); its tangents to the bearing
    come from bracketing (tests/model/test_closure.py's touching_angle, not the
    closure's formulas), the string is anchored where the normal is theta, and
    the strands, the bearing wrap and the wound arcs must add up to L."""
    from optdesign.cam.simulate import solve_taut
    from tests.model.test_closure import touching_angle

    R, (dx, dy) = 1.2, offset
    r0, r3, d, L = 1.7, 1.9, 10.15, 34.7
    alpha = np.radians([0.0, 37.0, 90.0, 173.0, 200.0, 281.0])
    x = solve_taut(FourierSupport.circle(R, 3, dx=dx, dy=dy), alpha, side, r0, r3, d, L)
    cx0 = -d if side == "left" else d
    for a, (theta, psi_e, psi_c) in zip(alpha, x.T):
        cx = cx0 + dx * np.cos(theta) - dy * np.sin(theta)
        cy = dx * np.sin(theta) + dy * np.cos(theta)
        bx, by = r0 * np.cos(a), r0 * np.sin(a)
        ext = touching_angle(cx, cy, bx, by, R, r3, -1)  # external strand: bearing on its right
        crossed = touching_angle(cx, cy, bx, by, R, r3, +1)
        ext = psi_e + np.angle(np.exp(1j * (ext - psi_e)))  # the simulator's branch (whole turns)
        crossed = psi_c + np.angle(np.exp(1j * (crossed - psi_c)))
        A = np.array([cx + R * np.cos(ext), cy + R * np.sin(ext)])
        D = np.array([cx + R * np.cos(crossed), cy + R * np.sin(crossed)])
        Bp = np.array([bx + r3 * np.cos(ext), by + r3 * np.sin(ext)])
        Cp = np.array([bx - r3 * np.cos(crossed), by - r3 * np.sin(crossed)])
        wrap = (np.arctan2(Bp[1] - by, Bp[0] - bx) - np.arctan2(Cp[1] - by, Cp[0] - bx)) % (2 * np.pi)
        wound = R * (theta - ext) + R * (theta - crossed)  # from each contact back to the anchor
        total = np.linalg.norm(Bp - A) + np.linalg.norm(Cp - D) + r3 * wrap + wound
        # measured: 1.4e-14 mm and 8.9e-16 rad at worst; the sign of h' flipped in the closure fails every case
        assert total == pytest.approx(L, abs=5e-14)
        assert psi_e == pytest.approx(ext, abs=3e-15) and psi_c == pytest.approx(crossed, abs=3e-15)
