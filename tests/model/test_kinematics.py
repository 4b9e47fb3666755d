import numpy as np
import pytest

from optdesign.model import Design, simulate
from optdesign.model.closure import drive_loop


def test_left_and_right_sides_are_point_symmetric(table2):
    """Right side at alpha = left side at alpha - pi, turned by pi. Errors
    today: 5.3e-15 rad (angles), 8.9e-16 rad (stroke), 0 (turning points);
    the tolerances are about 3x, or a few ulps where the error is 0."""
    alpha = np.linspace(0, 2 * np.pi, 1000, endpoint=False)
    p = table2.as_vector()
    right = drive_loop(alpha, "right", *p).theta
    left_shifted = drive_loop(alpha - np.pi, "left", *p).theta + np.pi
    np.testing.assert_allclose(right, left_shifted, rtol=0, atol=2e-14)
    k = simulate(table2)
    assert k.stroke_right == pytest.approx(k.stroke_left, abs=3e-15)
    assert (k.right.alpha_max - k.left.alpha_max) % (2 * np.pi) == pytest.approx(np.pi, abs=2e-15)


def test_far_field_stroke_is_2_r0_over_r1():
    r0, r1 = 1.7, 1.2
    errors = []
    for d in (1e2, 1e3, 1e4):
        design = Design(r0=r0, r1=r1, r3=1.9, d=d, L=2 * d + 10)
        errors.append(abs(simulate(design, 720).stroke_left - 2 * r0 / r1))
    assert errors[-1] < 1e-6 * (2 * r0 / r1)
    assert errors[0] > 50 * errors[1] > 2500 * errors[2]  # falls like 1/d^2


@pytest.mark.parametrize("d", [3.0, 4.0, 10.15, 1e3])  # d = 3: the pin swings 0.6 rad off the axis
def test_point_bearing_stroke_is_exactly_2_r0_over_r1_at_any_d(d):
    """With r3 = 0 the taut angle changes by 1/r1 per mm along the pin's
    string (its level sets are involutes of the roller), and the pin's circle
    meets a tangent line through its centre at two opposite points, so the
    stroke is exactly the diameter 2 r0 over r1, and the turning points are
    half a turn apart. Errors today: stroke 1.9e-14 rad at worst (d = 1e3),
    half turn 4.4e-16 rad."""
    design = Design(r0=1.7, r1=1.2, r3=0.0, d=d, L=2 * d + 10)
    k = simulate(design, 720)
    assert k.stroke_left == pytest.approx(2 * 1.7 / 1.2, abs=6e-14)
    assert (k.left.alpha_max - k.left.alpha_min) % (2 * np.pi) == pytest.approx(np.pi, abs=2e-15)


def test_far_field_needs_no_cam():
    """With d >> r0 the two taut angles agree: stuck/slack falls like 1/d."""
    peaks = [simulate(Design(1.7, 1.2, 1.9, d, 2 * d + 10), 720).stuck_slack_peak for d in (1e2, 1e3, 1e4)]
    ratios = np.array(peaks[:-1]) / np.array(peaks[1:])
    assert np.all((ratios > 9) & (ratios < 11))
    assert peaks[-1] < 1e-3  # mm


def test_turning_points_come_before_180_and_360_and_close_in_as_d_grows(table2):
    leads = []
    for d in (8.0, 10.15, 20.0, 80.0):
        k = simulate(table2.with_(d=d, L=2 * d + 15))
        leads.append(180.0 - np.degrees(k.left.alpha_max))
        assert 0 < 360.0 - np.degrees(k.left.alpha_min) < 20
    assert all(a > b > 0 for a, b in zip(leads, leads[1:]))


def test_turning_points_are_stationary(table2):
    k = simulate(table2, 360)
    fine = np.linspace(k.left.alpha_max - 1e-3, k.left.alpha_max + 1e-3, 2001)
    th = drive_loop(fine, "left", *table2.as_vector()).theta
    assert abs(fine[np.argmax(th)] - k.left.alpha_max) <= 1.01e-6


def test_mismatch_is_the_even_harmonic_of_one_roller(table2):
    """Both strings taut at once exactly when theta_L(a) + theta_L(a - pi) is
    constant. Errors today: 4.6e-15 and 5.3e-15 rad."""
    k = simulate(table2, 720)
    p = table2.as_vector()
    s = k.theta_left + drive_loop(k.alpha - np.pi, "left", *p).theta
    np.testing.assert_allclose(k.mismatch - k.mismatch.mean(), -(s - s.mean()), rtol=0, atol=1.6e-14)
    np.testing.assert_allclose(k.mismatch[:360], k.mismatch[360:], rtol=0, atol=1.6e-14)  # pi-periodic


def test_stuck_slack_is_centred_for_the_best_assembly(table2):
    k = simulate(table2)
    # Centred on the exact extremes; the 0.1 deg grid's own extremes lie
    # inside them by O(h^2): 1.1e-7 mm (centring) and 1.7e-8 mm (peak) today.
    assert k.stuck_slack.max() == pytest.approx(-k.stuck_slack.min(), abs=3.5e-7)
    assert k.stuck_slack_peak == pytest.approx(np.max(np.abs(k.stuck_slack)), abs=5e-8)
    assert k.stuck_slack_peak >= np.max(np.abs(k.stuck_slack))
    # Peak = r1 times the spread of S = theta_L(a) + theta_L(a - pi), from the
    # closure alone on a fine grid (1e-3 deg: O(h^2) ~ 1e-11 mm).
    fine = np.linspace(0, np.pi, 180001)
    p = table2.as_vector()
    S = drive_loop(fine, "left", *p).theta + drive_loop(fine - np.pi, "left", *p).theta
    assert k.stuck_slack_peak == pytest.approx(table2.r1 * np.ptp(S), abs=1e-10)
    # The sign from the physics alone: the phase keeper holds theta_L + theta_R
    # at its mid value, so where the taut angles' sum S is above it both rollers
    # sit clockwise of their taut angles, where a loop needs less than its length
    # (L + 2 r1 (theta - theta_taut), model notes section 7): slack, < 0. So
    # stuck_slack = -2 r1 (S(a) - mid S).
    S_grid = drive_loop(k.alpha, "left", *p).theta + drive_loop(k.alpha - np.pi, "left", *p).theta
    mid = 0.5 * (S.max() + S.min())
    np.testing.assert_allclose(k.stuck_slack, -2 * table2.r1 * (S_grid - mid), rtol=0, atol=3.5e-11)  # 1.1e-11 mm today
    coarse = simulate(table2, 36)  # refinement makes the peak independent of the grid
    assert coarse.stuck_slack_peak == pytest.approx(k.stuck_slack_peak, abs=7e-15)  # 2.2e-15 today


def test_flapping_angles_are_point_symmetric_and_centred(table2):
    """The right wing does what the left did half a turn earlier:
    flap_right(a) + flap_left(a - pi) is constant (1.2e-14 rad spread today).
    The left flaps about zero (mid-stroke): its grid extremes are +-stroke/2
    to O(h^2), 1.3e-7 rad today."""
    k = simulate(table2)
    assert np.ptp(k.flap_right + np.roll(k.flap_left, k.alpha.size // 2)) < 4e-14
    assert k.flap_left.max() == pytest.approx(k.stroke_left / 2, abs=4e-7)
    assert -k.flap_left.min() == pytest.approx(k.stroke_left / 2, abs=4e-7)


def test_string_length_only_shifts_the_angle(table2):
    """dl more string turns the roller back by dl / (2 r1) (two strands).
    Errors today: 2.2e-15 rad, 0, 6.4e-15 mm."""
    a = simulate(table2, 720)
    b = simulate(table2.with_(L=40.0), 720)
    np.testing.assert_allclose(b.theta_left - a.theta_left, (40.0 - 34.7) / (2 * 1.2), rtol=0, atol=7e-15)
    assert b.stroke_left == pytest.approx(a.stroke_left, abs=2e-15)
    np.testing.assert_allclose(b.stuck_slack, a.stuck_slack, rtol=0, atol=2e-14)
