"""The loop closes with the right tangents: checked by rebuilding it point by point."""

import numpy as np
import pytest
from scipy.optimize import brentq

from optdesign.model import Design, drive_loop


def touching_angle(cx, cy, bx, by, r1, r3, bearing_side):
    """Polar angle (about the roller) of a tangent leaving the roller's upper
    half toward the bearing, roller on its right; bearing at signed distance
    bearing_side * r3. Solved by bracketing, not by the model's formula."""

    def f(psi):
        ax, ay = cx + r1 * np.cos(psi), cy + r1 * np.sin(psi)
        return (bx - ax) * np.cos(psi) + (by - ay) * np.sin(psi) - bearing_side * r3

    home = np.arctan2(by - cy, bx - cx)
    return brentq(f, home + 1e-9, home + np.pi - 1e-9, xtol=1e-15)


@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize("alpha", np.radians([0, 37, 90, 173, 200, 281]))
def test_rebuilt_string_has_length_L(table2, side, alpha):
    r0, r1, r3, d, L = table2.as_vector()
    cx = -d if side == "left" else d
    bx, by = r0 * np.cos(alpha), r0 * np.sin(alpha)
    psi_a = touching_angle(cx, 0, bx, by, r1, r3, -1)  # external: bearing on the right too
    psi_d = touching_angle(cx, 0, bx, by, r1, r3, +1)  # crossed: bearing on the left
    A = np.array([cx + r1 * np.cos(psi_a), r1 * np.sin(psi_a)])
    D = np.array([cx + r1 * np.cos(psi_d), r1 * np.sin(psi_d)])
    Bp = np.array([bx + r3 * np.cos(psi_a), by + r3 * np.sin(psi_a)])
    Cp = np.array([bx - r3 * np.cos(psi_d), by - r3 * np.sin(psi_d)])
    # The string wraps the bearing's far side: clockwise from B to C.
    ang_b = np.arctan2(Bp[1] - by, Bp[0] - bx)
    ang_c = np.arctan2(Cp[1] - by, Cp[0] - bx)
    wrap = (ang_b - ang_c) % (2 * np.pi)
    assert wrap > np.pi
    loop = drive_loop(alpha, side, *table2.as_vector())
    # Angles are defined up to whole turns: take the model's branch.
    psi_a = loop.psi_ext + np.angle(np.exp(1j * (psi_a - loop.psi_ext)))
    psi_d = loop.psi_crossed + np.angle(np.exp(1j * (psi_d - loop.psi_crossed)))
    theta = loop.theta
    wound = r1 * (theta - psi_a) + r1 * (theta - psi_d)  # both strands, same sense
    total = np.linalg.norm(Bp - A) + np.linalg.norm(Cp - D) + r3 * wrap + wound
    # Errors today, worst of the 12 cases: 7.1e-15 mm, 8.9e-16 and 2.2e-16 rad.
    assert total == pytest.approx(L, abs=2.2e-14)
    assert loop.psi_ext == pytest.approx(psi_a, abs=3e-15)
    assert loop.psi_crossed == pytest.approx(psi_d, abs=3e-15)


def test_loops_leave_the_top_of_the_left_and_bottom_of_the_right_roller(table2):
    alpha = np.linspace(0, 2 * np.pi, 360, endpoint=False)
    left = drive_loop(alpha, "left", *table2.as_vector())
    right = drive_loop(alpha, "right", *table2.as_vector())
    assert np.all(np.sin(left.psi_ext) > 0) and np.all(np.sin(left.psi_crossed) > 0)
    assert np.all(np.sin(right.psi_ext) < 0) and np.all(np.sin(right.psi_crossed) < 0)


def test_pulling_the_loop_out_turns_the_roller_back(table2):
    """Free length up by dl -> E moves back by dl / (2 r1): the crank pulling
    the loop out turns the roller back, and at a fixed crank angle dl of
    string taken from the wound part (L down by dl) turns it by -dl / (2 r1)
    with the free strands unchanged."""
    near = drive_loop(np.pi, "left", *table2.as_vector())
    far = drive_loop(0.0, "left", *table2.as_vector())
    assert far.free > near.free and far.theta < near.theta
    r0, r1, r3, d, L = table2.as_vector()
    for alpha in (0.0, 1.0, np.pi, 4.0):
        base, shorter = drive_loop(alpha, "left", r0, r1, r3, d, L), drive_loop(alpha, "left", r0, r1, r3, d, L - 0.01)
        assert shorter.free == pytest.approx(base.free, abs=1e-14)
        assert shorter.theta - base.theta == pytest.approx(-0.01 / (2 * r1), abs=1e-14)


def test_point_bearing_is_one_string_of_half_length(table2):
    """r3 = 0 exactly: one string of L/2 from the crank pin, tangent, wound on."""
    point = table2.with_(r3=0.0)
    alpha = np.linspace(0, 2 * np.pi, 721)
    x, y = point.r0 * np.cos(alpha) + point.d, point.r0 * np.sin(alpha)
    dist = np.hypot(x, y)
    tangent = np.sqrt(dist**2 - point.r1**2)
    expected = np.arctan2(y, x) + np.arccos(point.r1 / dist) + (point.L / 2 - tangent) / point.r1
    got = drive_loop(alpha, "left", *point.as_vector()).theta
    np.testing.assert_allclose(got, expected, rtol=0, atol=1.1e-14)  # 3.6e-15 rad today


def test_r3_to_zero_is_continuous(table2):
    alpha = np.linspace(0, 2 * np.pi, 721)
    at0 = drive_loop(alpha, "left", *table2.with_(r3=0.0).as_vector()).theta
    errs = []
    for eps in (1e-2, 1e-3, 1e-4, 1e-5):
        th = drive_loop(alpha, "left", *table2.with_(r3=eps).as_vector()).theta
        errs.append(np.max(np.abs(th - at0)))
    assert errs[-1] < 1e-4
    # First order in r3: each tenfold step shrinks the gap about tenfold.
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    assert np.all((ratios > 8) & (ratios < 12))


def test_bad_side_is_refused(table2):
    with pytest.raises(ValueError, match="side"):
        drive_loop(0.0, "middle", *table2.as_vector())


def test_design_is_frozen(table2):
    from dataclasses import FrozenInstanceError

    with pytest.raises(FrozenInstanceError):
        table2.r0 = 2.0
    assert isinstance(table2, Design)
