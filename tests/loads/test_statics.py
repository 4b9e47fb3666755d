"""Quasi-static claims of the loads model (model notes, section 7)."""

import re
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from optdesign.loads.model import smax
from optdesign.loads.periodic import kinematic_beta, quasi_static
from optdesign.model import simulate
from optdesign.model.kinematics import crank_grid

ROOT = Path(__file__).resolve().parents[2]
SIGN = re.compile(r"each\s+loop's\s+stretch\s+is\s+`s0\s*([-+\u2212])\s*stuck_slack\s*/\s*2`")


def documented_signs() -> dict:
    """The sign of the documented sentence "each loop's stretch is `s0 ± stuck_slack/2`",
    in README.md and every docs/*.md that states it: {file: [+1 or -1, ...]}."""
    found = {}
    for path in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        if path.is_file():
            signs = [1 if m.group(1) == "+" else -1 for m in SIGN.finditer(path.read_text(encoding="utf-8"))]
            if signs:
                found[path.name] = signs
    return found


def test_both_taut_beta_is_the_mean_and_tension_follows_stuck_slack(circle, model):
    """With no inertia, air or losses, and a pretension above half the peak
    stuck/slack (both loops taut), beta is the mean of the two taut flapping
    angles and each tension is k (s0 + stuck_slack / 2), with stuck_slack as
    simulate reports it (> 0 stuck). This pins simulate's sign convention to the
    stretch s = s0 + 2 r1 (theta - theta_taut) of the loads model: a flipped
    sign on either side fails here. And it quotes the documentation: the sign
    each document states for "each loop's stretch is `s0 ± stuck_slack/2`"
    is the one the model gives, so a document with the wrong sign fails too."""
    docs = documented_signs()
    assert docs, "no README.md or docs/*.md states each loop's stretch as `s0 ± stuck_slack/2`"
    k = simulate(circle.design, 720)
    m = model.with_(s0=1e-3 * (0.5 * 1e3 * k.stuck_slack_peak + 20.0))  # 20 um above half the peak
    alpha = crank_grid(720)
    beta, T, _ = quasi_static(circle, m, alpha)
    assert_allclose(beta, 0.5 * (k.flap_left + k.flap_right), rtol=0, atol=1e-9)
    assert_allclose(beta, kinematic_beta(circle, alpha), rtol=0, atol=1e-9)
    stretch = m.s0 + 0.5 * k.stuck_slack
    expected = m.k * stretch
    for name, signs in docs.items():  # what the documents say, against the model
        for sign in signs:
            said = m.s0 + sign * 0.5 * k.stuck_slack
            assert np.max(np.abs(T[0] / m.k - said)) < 1e-3 * np.max(np.abs(k.stuck_slack)), (
                f"{name} states each loop's stretch as s0 {'+' if sign > 0 else '-'} stuck_slack/2; "
                f"the model gives s0 + stuck_slack/2")
    # the smooth max adds at most k w^2 / (4 s) at stretch s >= 20 um: 6.3e-5 N here
    bound = m.k * m.width**2 / (4 * stretch.min())
    for side in (0, 1):
        assert_allclose(T[side], m.k * smax(stretch, m.width), rtol=1e-9, atol=0)
        assert np.all((T[side] - expected >= 0) & (T[side] - expected <= 1.001 * bound))


def test_elastic_stretch_alone_costs_no_crank_work(circle, model):
    """Lossless and quasi-static: the crank torque dU/dalpha integrates to zero
    over a turn (periodic trapezoid, spectrally accurate), to 1e-6 of the
    work it moves back and forth."""
    alpha = crank_grid(720)
    _, _, tau = quasi_static(circle, model.lossless(), alpha)
    h = 2 * np.pi / alpha.size
    moved = np.sum(np.abs(tau)) * h
    assert moved > 1e-3  # there is torque ripple to cancel
    assert abs(np.sum(tau) * h) < 1e-6 * moved


def test_the_crank_torque_is_the_tensions_virtual_work(circle, model):
    """Lossless and quasi-static: the crank torque is what the two tensions do
    per radian of crank, sum T_i ds_i/dalpha at the wing's angle, the string
    rates by central differences of the rollers' stretches (not the energy's
    derivative the model takes); a wrong sign or factor in tau fails here,
    where a zero integral over the turn would not."""
    m = model.lossless()
    alpha = crank_grid(72)
    beta, T, tau = quasi_static(circle, m, alpha)
    d = 1e-6
    up, down = circle.stretches(alpha + d, beta, m.s0), circle.stretches(alpha - d, beta, m.s0)
    work = sum(T[i] * (np.asarray(up[i]) - np.asarray(down[i])) / (2 * d) for i in (0, 1))
    # measured: 1.4e-8 of the largest torque (0.87 N mm; the differences' error)
    assert np.max(np.abs(tau - work)) < 5e-8 * np.max(np.abs(tau))


def test_stretch_of_the_circle_is_the_closure_model(circle):
    """s = s0 + 2 r1 (theta - theta_taut): zero at the taut angle, 2 r1 per radian."""
    alpha = crank_grid(36)
    th, _, _ = circle.taut(alpha, "left")
    assert_allclose(circle.stretch(alpha, th, "left", 0.0), 0.0, rtol=0, atol=1e-15)
    assert_allclose(circle.stretch(alpha, th + 0.01, "left", 0.003), 0.003 + 0.024, rtol=1e-12)


@pytest.mark.parametrize("side", ["left", "right"])
def test_the_loops_pull_against_each_other(circle, model, side):
    """A larger beta stretches the right loop and slackens the left one."""
    alpha = np.array([0.3])
    sl0, sr0 = circle.stretches(alpha, 0.1, model.s0)
    sl1, sr1 = circle.stretches(alpha, 0.11, model.s0)
    assert sl1 < sl0 and sr1 > sr0


def test_where_the_kinematics_say_the_loops_are_loose_both_strings_are_slack(circle, model):
    """Quasi-static, with a pretension of a tenth of the peak stuck/slack: where
    the mean stretch s0 + stuck_slack / 2 (simulate's) is negative the wing
    floats between two slack strings, whose tensions are only the smooth max's
    tail (at most k w^2 / (4 |s|)); where it is positive both pull with k s.
    A tension that stayed up in the slack part of the turn, or a slack part
    that did not follow the kinematics, fails here."""
    k = simulate(circle.design, 720)
    m = model.with_(s0=0.1 * k.stuck_slack_peak)
    beta, T, _ = quasi_static(circle, m, crank_grid(720))
    s = m.s0 + 0.5 * k.stuck_slack
    loose, taut = s < -0.02, s > 0.02  # 20 um either side of zero
    assert loose.sum() > 100 and taut.sum() > 100
    tail = m.k * m.width**2 / (4 * 0.02)
    assert np.all(T[:, loose] <= 1.001 * tail) and np.all(T[:, loose] >= 0.0)
    assert np.all(T[:, taut] >= m.k * s[taut]) and np.all(T[:, taut] <= m.k * s[taut] + 1.001 * tail)
