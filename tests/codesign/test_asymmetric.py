"""Independent left and right parts: the asymmetric closure (model notes, section 8)."""

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from optdesign.design.yield_ import MC_POINTS, draw_parts, judge_builds, monte_carlo
from optdesign.model import Design, simulate
from optdesign.model.batch import pair_figures, stroke_and_peak
from optdesign.problem.load import parse_problem
from tests.conftest import TABLE2


def problem(**tolerances):
    return parse_problem({"name": "t", "design": dict(TABLE2), "stroke": {"target_deg": 160.0, "tolerance_deg": 1.0},
                          "wing": {"redundancy": 0.85}, "tolerances": tolerances})


def test_twins_reproduce_todays_kinematics_bit_for_bit():
    d = Design(**TABLE2)
    a, b = simulate(d, 720), simulate(d, 720, right=Design(**TABLE2))
    assert a.stuck_slack_peak == b.stuck_slack_peak and a.stroke_right == b.stroke_right
    assert np.array_equal(a.stuck_slack, b.stuck_slack)
    P = np.array(d.as_vector())[:, None] + np.linspace(-0.01, 0.01, 7)[None, :]
    stroke, peak = stroke_and_peak(P, MC_POINTS)
    f = pair_figures(P, P, MC_POINTS)
    assert np.max(np.abs(f.stroke_left - stroke)) < 1e-12 and np.max(np.abs(f.stroke_right - stroke)) < 1e-12
    assert np.max(np.abs(f.peak() - peak)) < 1e-12


def test_shared_parts_give_todays_yield_figures():
    pr = problem(parts="shared", samples=2000)
    mc = monte_carlo(pr, Design(**TABLE2))
    PL, PR = draw_parts(Design(**TABLE2), pr, 2000)
    assert PL is PR
    stroke, peak = stroke_and_peak(PL, MC_POINTS)  # today's one-grid path
    ok = mc.builds.closes
    assert np.max(np.abs(mc.builds.stroke_deg[ok] - np.degrees(stroke[ok]))) < 1e-12
    assert np.max(np.abs(mc.builds.peak_um[ok] - 1e3 * peak[ok])) < 1e-9


def point_bearing_theta(alpha, cx, r0, r1, L):
    """r3 = 0 (Section 5): one string of length L/2 from the crank pin,
    tangent to the roller (roller on the strand's right), wound on it."""
    dx, dy = r0 * np.cos(alpha) - cx, r0 * np.sin(alpha)
    rho = np.hypot(dx, dy)
    home = 0.0 if cx < 0 else np.pi  # the direction roller -> gear centre: no wrap of the polar angle
    phi = home + np.arctan2(dy * np.cos(home) - dx * np.sin(home), dx * np.cos(home) + dy * np.sin(home))
    return phi + np.arccos(r1 / rho) + (L / 2 - np.sqrt(rho**2 - r1**2)) / r1


def extremes(f):
    """(max, min) of a 2 pi-periodic f, grid then bounded refinement."""
    a = np.linspace(0, 2 * np.pi, 4001)
    out = []
    for sign in (1, -1):
        i = int(np.argmax(sign * f(a)))
        r = minimize_scalar(lambda t, s=sign: -s * f(t), bounds=(a[i] - 0.01, a[i] + 0.01), method="bounded",
                            options={"xatol": 1e-12})
        out.append(float(f(r.x)))
    return out


def test_asymmetric_circle_pair_against_the_point_bearing_law():
    left = Design(r0=1.7, r1=1.2, r3=0.0, d=10.15, L=34.7)
    right = Design(r0=1.7, r1=1.25, r3=0.0, d=10.2, L=34.9)  # another roller, another hole, another string
    k = simulate(left, 720, right=right)
    thl = lambda a: point_bearing_theta(a, -left.d, 1.7, left.r1, left.L)  # noqa: E731
    thr = lambda a: point_bearing_theta(a, right.d, 1.7, right.r1, right.L)  # noqa: E731
    for th, got in ((thl, k.stroke_left), (thr, k.stroke_right)):
        hi, lo = extremes(th)
        assert got == pytest.approx(hi - lo, abs=1e-9)
    hi, lo = extremes(lambda a: thl(a) + thr(a))
    assert k.stuck_slack_peak == pytest.approx(0.5 * (left.r1 + right.r1) * (hi - lo), abs=1e-9)
    # a larger right roller: a smaller right stroke, by about 2 r0 dr1 / r1^2 (section 8)
    assert k.stroke_left - k.stroke_right == pytest.approx(2 * 1.7 * 0.05 / 1.2**2, rel=0.1)
    # and the batch model agrees
    f = pair_figures(np.array(left.as_vector())[:, None], np.array(right.as_vector())[:, None], 180)
    assert f.stroke_right[0] == pytest.approx(k.stroke_right, abs=1e-9)
    assert f.peak()[0] == pytest.approx(k.stuck_slack_peak, abs=1e-8)  # vertex on 180 points: 1.2e-9 mm


def test_batch_pairs_equal_simulate_for_random_asymmetric_builds():
    pr = problem(r0=0.05, r1=0.05, r3=0.05, d=0.05, L=0.05)
    PL, PR = draw_parts(Design(**TABLE2), pr, 12, seed=3)
    b = judge_builds(pr, PL, PR=PR)
    for i in range(12):
        k = simulate(Design(*PL[:, i]), 1440, right=Design(*PR[:, i]))
        assert b.stroke_deg[i] == pytest.approx(np.degrees(k.stroke_left), abs=1e-7)
        assert b.stroke_right_deg[i] == pytest.approx(np.degrees(k.stroke_right), abs=1e-7)
        assert b.peak_um[i] == pytest.approx(1e3 * k.stuck_slack_peak, abs=1e-6)


def test_independent_parts_lower_the_article_yield():
    # Issue 13's table: 75.0 % with parts that err together, 59.7 % independent (Table 2)
    shared = monte_carlo(problem(parts="shared", samples=4000), Design(**TABLE2))
    indep = monte_carlo(problem(samples=4000), Design(**TABLE2))
    assert indep.value < shared.value - 0.08
    assert np.nanpercentile(indep.builds.peak_um, 95) > np.nanpercentile(shared.builds.peak_um, 95) + 5


def test_fixed_assembly_counts_an_off_centre_mismatch():
    adj = monte_carlo(problem(samples=2000), Design(**TABLE2))
    fix = monte_carlo(problem(samples=2000, assembly="fixed"), Design(**TABLE2))
    assert np.all(fix.builds.peak_um >= adj.builds.peak_um - 1e-9)
    assert np.nanmean(fix.builds.peak_um) > np.nanmean(adj.builds.peak_um) + 1.0


def test_circle_phase_error_adds_its_lever_arm_times_the_error():
    # adjusted within +-P: each build's best assembly (simulate, build by build) plus its own phase
    # error e; for a circle the peak grows by exactly the mean lever arm 2 r1 times |e|
    pr = problem(r1=0.01, d=0.01, L=0.05, assembly={"phase": "adjusted", "precision_deg": 1.0})
    mc = monte_carlo(pr, Design(**TABLE2), 40)
    e = np.radians(1.0) * np.random.default_rng([0, 29]).uniform(-1, 1, 40)
    for i in range(40):
        k = simulate(Design(*mc.builds.P[:, i]), 1440, right=Design(*mc.builds.PR[:, i]))
        arm = mc.builds.P[1, i] + mc.builds.PR[1, i]
        assert mc.builds.peak_um[i] == pytest.approx(1e3 * (k.stuck_slack_peak + arm * abs(e[i])), abs=1e-5)
    assert np.max(np.abs(e)) > np.radians(0.8)  # the errors are drawn over the band


def test_plain_assembly_forms_read_as_the_mapping():
    assert problem(assembly="fixed").tolerances.assembly.phase == "fixed"
    a = problem(assembly="adjusted").tolerances.assembly
    assert (a.phase, a.precision_deg) == ("adjusted", 0.0)
