"""Monte Carlo yield and first-order propagation: claims that can fail."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from optdesign.design.propagation import first_order, margin_function
from optdesign.design.yield_ import MC_POINTS, draw, monte_carlo, wilson
from optdesign.model import Design, simulate
from optdesign.model.batch import stroke_and_peak
from optdesign.problem.load import parse_problem
from tests.conftest import TABLE2


def problem(**changes):
    """A ye2023-like problem at Table 2, in which only what a test sets binds."""
    data = {"name": "t", "design": dict(TABLE2), "stroke": {"target_deg": 160.0, "tolerance_deg": 1.0},
            "wing": {"redundancy": 0.85}}
    for key, value in changes.items():
        data[key] = value
    return parse_problem(data)


def test_one_grid_stroke_and_peak_equal_simulate():
    # The grid only locates the extremes; the values come from the exact model.
    rng = np.random.default_rng(5)
    designs = []
    while len(designs) < 30:
        r0, r1, r3, d = rng.uniform([0.8, 0.6, 0.0, 4.0], [3.0, 2.5, 2.5, 15.0])
        if r0 / r1 > 3.0:  # a stroke of a full turn or more is beyond the closure model
            continue
        try:
            designs.append(Design(r0, r1, r3, d, 2 * d + 20))
        except ValueError:
            continue
    stroke, peak = stroke_and_peak(np.array([d.as_vector() for d in designs]).T, MC_POINTS)
    ref = [simulate(d, 3600) for d in designs]
    # measured: 6.0e-8 deg and 1.3e-7 um worst at 180 points
    assert_allclose(np.degrees(stroke), [np.degrees(k.stroke_left) for k in ref], rtol=0, atol=2e-7)
    assert_allclose(1e3 * peak, [1e3 * k.stuck_slack_peak for k in ref], rtol=0, atol=4e-7)


def test_first_order_sigma_equals_monte_carlo_where_both_are_known():
    # bearing_width is linear: sigma = 2 sqrt(s_r0^2 + s_r3^2) exactly, s = t / sqrt(3);
    # the stroke is smooth and t small, so first order is close. The sample std
    # of 40 000 builds errs by about 1/sqrt(2 n) = 0.35 %; tolerance 1.5 %.
    pr = problem(tolerances={"r0": 0.01, "r1": 0.01, "r3": 0.01, "d": 0.01, "L": 0.01, "samples": 40000,
                             "parts": "shared"})
    design = Design(**TABLE2)
    fo = first_order(pr, design)
    assert fo["sigma"]["bearing_width"] == pytest.approx(2 * np.sqrt(2) * 0.01 / np.sqrt(3), rel=1e-12)
    mc = monte_carlo(pr, design)
    b = mc.builds
    assert np.std(b.margins["bearing_width"]) == pytest.approx(fo["sigma"]["bearing_width"], rel=0.015)
    assert np.std(b.stroke_deg) == pytest.approx(fo["stroke"]["sigma"], rel=0.015)
    assert np.std(b.peak_um) == pytest.approx(fo["stuck_slack_peak"]["sigma"], rel=0.015)


def test_stroke_gradient_equals_finite_differences_and_L_does_not_count():
    pr = problem()
    design = Design(**TABLE2)
    k = simulate(design, 720)
    fn, names = margin_function(pr)
    _, J = fn(design.as_vector(), k.left.alpha_max, k.left.alpha_min)
    J = np.asarray(J)
    row = J[names.index("stroke_min")]  # margin = stroke - lower bound
    h = 1e-6
    for i, n in enumerate(("r0", "r1", "r3", "d")):
        up = np.degrees(simulate(design.with_(**{n: getattr(design, n) + h}), 720).stroke_left)
        dn = np.degrees(simulate(design.with_(**{n: getattr(design, n) - h}), 720).stroke_left)
        # central difference error ~h^2 stroke''' plus 1e-13 / h rounding: ~1e-6 deg/mm
        assert row[i] == pytest.approx((up - dn) / (2 * h), abs=1e-4)
    assert np.all(J[:, 4] == 0)  # L only shifts theta: no constraint a build meets depends on it


def test_yield_is_one_at_zero_tolerance_strictly_inside():
    pr = problem(tolerances={"r0": 0, "r1": 0, "r3": 0, "d": 0, "L": 0, "samples": 500})
    mc = monte_carlo(pr, Design(**TABLE2))
    assert mc.value == 1.0 and mc.passed == 500


def test_centred_design_in_symmetric_band_loses_yield_as_t_grows():
    stroke = float(np.degrees(simulate(Design(**TABLE2), 720).stroke_left))
    yields = []
    for t in (0.001, 0.003, 0.006, 0.012):
        pr = problem(stroke={"target_deg": stroke, "tolerance_deg": 0.5},
                     tolerances={"r0": t, "r1": t, "r3": t, "d": t, "L": t, "samples": 4000})
        yields.append(monte_carlo(pr, Design(**TABLE2)).value)
    # +-0.5 deg against sigma = 0.47 deg at t = 0.005: from all builds to a third
    assert yields[0] == 1.0
    assert all(a > b for a, b in zip(yields, yields[1:])), yields
    assert yields[-1] < 0.5


def test_same_seed_same_builds_and_another_seed_other_builds():
    pr = problem(tolerances={"samples": 2000, "seed": 7})
    a, b = monte_carlo(pr, Design(**TABLE2)), monte_carlo(pr, Design(**TABLE2))
    assert np.array_equal(a.builds.P, b.builds.P) and np.array_equal(a.builds.stroke_deg, b.builds.stroke_deg)
    assert a.value == b.value
    c = monte_carlo(pr, Design(**TABLE2), seed=8)
    assert not np.array_equal(a.builds.P, c.builds.P)
    # the first n builds of a larger sample are the n-build draw
    assert np.array_equal(draw(Design(**TABLE2), pr, 500), draw(Design(**TABLE2), pr, 2000)[:, :500])


def test_normal_tolerances_have_sigma_t_over_3():
    pr = problem(tolerances={"r0": 0.03, "distribution": "normal", "samples": 40000})
    e = draw(Design(**TABLE2), pr, 40000)[0] - TABLE2["r0"]
    assert np.std(e) == pytest.approx(0.01, rel=0.02)  # sample std error ~0.35 %


def test_builds_that_cannot_close_count_as_failed_not_errors():
    # r0 + r3 + r1 = 4.799 against d = 4.8: about half the builds overlap
    d = dict(r0=1.0, r1=1.0, r3=2.799, d=4.8, L=30.0)
    pr = parse_problem({"name": "t", "design": d, "collision_margin": 1.0, "wing": {"clearance_reading": "none"},
                        "stroke": {"target_deg": 100.0, "tolerance_deg": None},
                        "tolerances": {"samples": 2000}})
    mc = monte_carlo(pr, Design(**d))
    frac = 1 - mc.builds.closes.mean()
    assert 0.2 < frac < 0.8
    assert mc.value <= 1 - frac and np.all(np.isnan(mc.builds.stroke_deg[~mc.builds.closes]))
    assert mc.constraint_yields()["closes"] == pytest.approx(1 - frac)


def test_wilson_interval_closed_forms():
    z = 1.959963984540054
    assert wilson(0, 10) == pytest.approx((0.0, z * z / (10 + z * z)), abs=1e-12)
    lo, hi = wilson(5, 10)
    assert lo + hi == pytest.approx(1.0, abs=1e-12) and lo < 0.5 < hi  # symmetric about 1/2
    assert wilson(10, 10)[1] == pytest.approx(1.0, abs=1e-12)


def test_a_build_that_turns_a_full_turn_fails_as_beyond_the_model(ye2023):
    """A build whose roller turns 360 deg or more per crank turn is outside the
    closure model (the string would wrap onto itself: simulate refuses such a
    design): the Monte Carlo fails it, whatever its margins say (found by a
    hostile user: builds at 370 deg passed a 358 +- 5 deg band)."""
    from optdesign.design.yield_ import judge_builds

    P = np.array([[1.7, 1.2, 1.9, 10.15, 34.7], [3.9, 1.2, 1.9, 20.0, 60.0]]).T  # 159.3 and 370.7 deg
    b = judge_builds(ye2023, P)
    assert b.stroke_deg[1] > 360.0
    assert list(b.closes) == [True, False] and not b.passed[1]


def test_each_normal_quantile_is_named_by_what_it_is():
    """A 95 % interval's half-width (Wilson) and a 95th percentile are two numbers."""
    from statistics import NormalDist

    from optdesign.design.yield_ import Z_TWO_SIDED_95
    from optdesign.model.assembly import Z_ONE_SIDED_95

    assert NormalDist().cdf(Z_ONE_SIDED_95) == pytest.approx(0.95, abs=1e-12)
    assert NormalDist().cdf(Z_TWO_SIDED_95) - NormalDist().cdf(-Z_TWO_SIDED_95) == pytest.approx(0.95, abs=1e-12)

