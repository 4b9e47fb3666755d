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
    # Measured today: 5.3e-15 rad and 8.9e-16 rad.
    np.testing.assert_allclose(ck.theta_right, np.roll(ck.theta_left, 360) + np.pi, rtol=0, atol=2e-14)
    assert ck.stroke_right == pytest.approx(ck.stroke_left, abs=3e-15)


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
