"""The Monte Carlo's figures on hand-made builds (design/yield_.py): the
Wilson interval against its textbook values, each constraint's own yield,
the percentiles, the regression shares of a known linear response, and the
first-order sigma of the peak against central differences of the exact model."""

import numpy as np
import pytest

from optdesign.design.propagation import sigmas
from optdesign.design.yield_ import (
    PART_ERRORS,
    Builds,
    CamYield,
    YieldResult,
    YieldStudy,
    draw,
    draw_parts,
    monte_carlo,
    part_errors,
    peak_first_order,
    regression_shares,
    wilson,
)
from optdesign.model import PARAMS, Design, simulate

TABLE2 = Design(r0=1.7, r1=1.2, r3=1.9, d=10.15, L=34.7)


def test_wilson_interval_is_the_textbook_one():
    # Wilson score interval at 95 % (z = 1.96): 8 of 10 -> [0.4902, 0.9433]; 0 of 10 -> [0, 0.2775]
    assert wilson(8, 10) == pytest.approx((0.4902, 0.9433), abs=1e-4)
    assert wilson(0, 10) == pytest.approx((0.0, 0.2775), abs=1e-4)
    assert wilson(10, 10) == pytest.approx((0.7225, 1.0), abs=1e-4)
    assert wilson(1, 1) == pytest.approx((0.2065, 1.0), abs=1e-4)
    assert wilson(0, 0) == (0.0, 1.0)  # no builds: nothing known


def result(margins, closes, stroke=None, peak=None, PR=None, stroke_r=None):
    n = closes.size
    P = np.tile(np.asarray(TABLE2.as_vector())[:, None], (1, n))
    stroke = np.linspace(150, 170, n) if stroke is None else stroke
    peak = np.linspace(10, 30, n) if peak is None else peak
    b = Builds(P, closes, stroke, peak, margins, P if PR is None else PR, stroke_r)
    return YieldResult(TABLE2, b, n, int(b.passed.sum()))


def test_each_constraint_yield_on_its_own_and_the_limiting_one():
    closes = np.array([True, True, True, True, False])
    margins = {"span": np.array([0.0, 1.0, -1e-9, 2.0, np.nan]),  # a zero margin is met; NaN (no close) fails
               "collision": np.array([1.0, -1.0, -2.0, 1.0, np.nan])}
    r = result(margins, closes)
    assert r.constraint_yields() == {"closes": 0.8, "span": 0.6, "collision": 0.4}
    assert r.limiting() == ("collision", 0.4)
    assert r.passed == 2 and r.value == 0.4  # builds 0 and 3 meet both and close
    s = r.summary()
    assert s["yield"] == 0.4 and s["samples"] == 5 and s["limiting"] == {"name": "collision", "yield": 0.4}
    assert s["interval_95"] == list(wilson(2, 5))


def test_percentiles_skip_the_builds_that_do_not_close():
    stroke = np.concatenate([np.arange(1.0, 102.0), [np.nan, np.nan]])  # 1..101, then two that do not close
    margins = {"wingtip_clearance": np.concatenate([np.arange(1.0, 102.0) - 51.0, [np.nan, np.nan]])}
    r = result(margins, np.isfinite(stroke), stroke=stroke, peak=2 * stroke)
    pc = r.percentiles()
    assert pc["stroke_deg"] == {"p1": 2.0, "p50": 51.0, "p95": 96.0, "p99": 100.0}  # order statistics of 1..101
    assert pc["stuck_slack_peak_um"] == {"p1": 4.0, "p50": 102.0, "p95": 192.0, "p99": 200.0}
    assert pc["wingtip_clearance_margin_deg"] == {"p1": -49.0, "p50": 0.0, "p95": 45.0, "p99": 49.0}
    assert "stroke_right_deg" not in pc  # twins: one stroke


def test_percentiles_of_the_right_wing_when_the_rollers_differ():
    closes = np.ones(101, bool)
    P = np.tile(np.asarray(TABLE2.as_vector())[:, None], (1, 101))
    r = result({}, closes, stroke=np.arange(1.0, 102.0), PR=P + 0.0, stroke_r=np.arange(101.0, 0.0, -1.0) + 10)
    assert r.percentiles()["stroke_right_deg"] == {"p1": 12.0, "p50": 61.0, "p95": 106.0, "p99": 110.0}
    empty = result({}, np.zeros(3, bool), stroke=np.full(3, np.nan), peak=np.full(3, np.nan))
    assert empty.percentiles()["stroke_deg"] == {"p1": None, "p50": None, "p95": None, "p99": None}


def test_regression_shares_of_a_known_linear_response():
    rng = np.random.default_rng(4)
    n = 4000
    E = rng.normal(size=(5, n)) * np.array([0.01, 0.02, 0.01, 0.03, 0.05])[:, None]
    P = np.asarray(TABLE2.as_vector())[:, None] + E
    slope = np.array([3.0, -20.0, 5.0, 0.0, 1.0])
    values = 160.0 + slope @ E
    values[7] = np.nan  # a build that does not close is left out
    b = Builds(P, np.isfinite(values), values, values, {})
    got = regression_shares(b, values, TABLE2)
    ok = np.isfinite(values)
    assert [got["gradient_per_mm"][n] for n in PARAMS] == pytest.approx(slope, abs=1e-9)
    terms = slope**2 * np.var(E[:, ok], axis=1)
    assert [got["share"][n] for n in PARAMS] == pytest.approx(terms / np.var(values[ok]), rel=1e-9)
    assert got["sigma"] == pytest.approx(np.std(values[ok]), rel=1e-12)


def test_draw_is_the_left_side_of_draw_parts(ye2023):
    left, right = draw_parts(TABLE2, ye2023, 50, seed=3)
    assert np.array_equal(draw(TABLE2, ye2023, 50, seed=3), left)
    assert not np.array_equal(left, right)  # ye2023: independent parts
    assert not np.array_equal(draw(TABLE2, ye2023, 50, seed=4), left)
    e = part_errors(left, right, TABLE2)
    assert set(e) == set(PART_ERRORS)
    x0 = TABLE2.as_dict()
    assert np.array_equal(e["r0"], left[0] - x0["r0"]) and np.array_equal(e["r3"], left[2] - x0["r3"])
    assert np.array_equal(e["r1_right"], right[1] - x0["r1"]) and np.array_equal(e["L_left"], left[4] - x0["L"])
    assert np.array_equal(e["d_right"], right[3] - x0["d"]) and np.array_equal(e["d_left"], left[3] - x0["d"])


def test_peak_sigma_is_the_central_difference_of_the_exact_model(ye2023):
    """Shared parts: sigma^2 = sum (d peak / d q_j sigma_j)^2, the derivative by
    central differences of the exact model (model.simulate), 1e-5 mm apart."""
    pr = ye2023.model_copy(update={"tolerances": ye2023.tolerances.model_copy(update={"parts": "shared"})})
    fo = peak_first_order(pr, TABLE2)
    s = dict(zip(PARAMS, sigmas(pr.tolerances)))
    grad = {}
    for n in PARAMS:
        h = 1e-5
        up, dn = (1e3 * simulate(TABLE2.with_(**{n: getattr(TABLE2, n) + e}), 7200).stuck_slack_peak for e in (h, -h))
        grad[n] = (up - dn) / (2 * h)
    assert fo["nominal_um"] == pytest.approx(1e3 * simulate(TABLE2, 7200).stuck_slack_peak, rel=1e-6)
    assert fo["gradient_um_per_mm"] == pytest.approx(grad, rel=1e-4, abs=1e-3)
    sigma = np.sqrt(sum((grad[n] * s[n]) ** 2 for n in PARAMS))
    assert fo["sigma_um"] == pytest.approx(sigma, rel=1e-5)
    terms = {n: (grad[n] * s[n]) ** 2 for n in PARAMS}
    assert fo["share"] == pytest.approx({n: t / sigma**2 for n, t in terms.items()}, abs=1e-6)
    assert fo["phase_modelled"] == "adjusted"
    # independent parts: the bearing (r0, r3) is one part of both loops, so its gradient is the same
    # central difference; each side's r1 is its own part, and the two sides' together are the shared r1's
    ind = peak_first_order(ye2023, TABLE2)["gradient_um_per_mm"]
    assert ind["r0"] == pytest.approx(grad["r0"], rel=1e-4) and ind["r3"] == pytest.approx(grad["r3"], rel=1e-4)
    for n in ("r1", "d", "L"):
        assert ind[f"{n}_left"] + ind[f"{n}_right"] == pytest.approx(grad[n], rel=1e-4, abs=1e-3)


def test_influential_reads_the_limiting_constraint_or_else_the_stroke():
    closes = np.ones(4, bool)
    fo = {"constraints": {"span": {"share": {"r0": 0.1, "d": 0.7, "r1": 0.2}}},
          "stroke": {"share": {"r1": 0.6, "L": 0.3, "r0": 0.1}}}
    limited = YieldStudy("x", result({"span": np.array([1.0, -1.0, 1.0, 1.0])}, closes), fo, {})
    assert limited.influential() == ["d", "r1"] and limited.influential(1) == ["d"]
    every = YieldStudy("x", result({"span": np.ones(4)}, closes), fo, {})
    assert every.influential(3) == ["r1", "L", "r0"]  # every build passes: the stroke's shares
    loose = YieldStudy("x", result({"span": np.array([1.0, 1.0, 1.0, np.nan])}, np.array([True, True, True, False])), fo, {})
    assert loose.mc.limiting() == ("closes", 0.75) and loose.influential() == ["r1", "L"]  # not a constraint: the stroke's


def test_yield_study_checks_the_first_order_by_the_monte_carlo(ye2023, monkeypatch):
    from optdesign import options
    from optdesign.design.propagation import first_order
    from optdesign.design.yield_ import yield_study

    shown = []
    monkeypatch.setattr(options, "progress", lambda it, what: shown.append(what) or it)
    st = yield_study(ye2023, TABLE2, "table2", samples=2000)
    assert st.which == "table2" and st.mc.samples == 2000 and shown == ["ye2023"]
    # the Monte Carlo's regression slopes of the stroke against the exact first-order gradients (left wing: left parts)
    fo = first_order(ye2023, TABLE2)["stroke"]["gradient_per_mm"]
    mc = st.mc_shares["stroke"]["gradient_per_mm"]
    for n in ("r0", "r1", "d"):
        assert mc[n] == pytest.approx(fo[n], rel=0.05), n
    assert set(st.mc_shares) == {"stroke", "stuck_slack_peak"}
    # independent parts: the peak's first order is by part error
    pk = st.first_order["stuck_slack_peak"]
    assert pk["unit"] == "um" and set(pk["share"]) == set(PART_ERRORS)
    assert pk["sigma"] == pytest.approx(peak_first_order(ye2023, TABLE2)["sigma_um"], rel=1e-12)


def test_cam_peaks_percentiles_and_the_monte_carlos_design(ye2023, monkeypatch):
    peaks = np.arange(1.0, 102.0)
    r = result({}, np.ones(101, bool), peak=peaks)
    cy = CamYield(TABLE2, r.builds, 101, 101)
    assert cy.stuck_slack_um(7.0) == {"nominal": 7.0, "p50": 51.0, "p95": 96.0, "p99": 100.0}
    shown = []
    from optdesign import options

    monkeypatch.setattr(options, "progress", lambda it, what: shown.append(what) or it)
    mc = monte_carlo(ye2023, TABLE2, 300, bar="ye2023")
    assert mc.design == TABLE2 and mc.samples == 300 and shown == ["ye2023"]  # the one bar, over the chunks


def _problem(**tolerances):
    from optdesign.problem.load import parse_problem
    from tests.conftest import TABLE2 as T2

    string = tolerances.pop("string", None)
    return parse_problem({"name": "p", "design": T2, "tolerances": tolerances, **({"string": string} if string else {})})


def test_a_spools_diameter_error_moves_both_pitch_radii_of_both_sides_by_half():
    zero = dict(r0=0.0, r1=0.0, r3=0.0, d=0.0, L=0.0, parts="independent", distribution="uniform")
    left, right = draw_parts(TABLE2, _problem(**zero, string={"tolerance": 0.02}), 300, seed=1)
    x0 = np.asarray(TABLE2.as_vector())[:, None]
    dl, dr = left - x0, right - x0
    assert np.allclose(dl[[0, 3, 4]], 0) and np.allclose(dr[[0, 3, 4]], 0)  # no part error: only r1, r3 move
    assert np.allclose(dl[1], dl[2]) and np.allclose(dl, dr)  # one spool: both pitch radii, both sides
    assert np.abs(dl[1]).max() <= 0.01 and np.abs(dl[1]).max() > 0.0095 and dl[1].std() > 0.004  # half of +-0.02


def test_with_exact_parts_the_peaks_spread_is_the_phase_error_of_its_seed():
    """Zero part tolerances, P = 1 deg: each build's peak is the nominal one plus 2 r1 |e|, e within +-1 deg."""
    pr = _problem(r0=0.0, r1=0.0, r3=0.0, d=0.0, L=0.0, assembly={"phase": "adjusted", "precision_deg": 1.0})
    nominal = 1e3 * simulate(TABLE2, 3600).stuck_slack_peak
    peaks = {s: monte_carlo(pr, TABLE2, 400, seed=s).builds.peak_um for s in (7, 8)}
    swing = 1e3 * 2 * TABLE2.r1 * np.radians(1.0)
    for v in peaks.values():
        assert v.min() >= nominal - 0.05 and v.max() <= nominal + swing + 0.05 and v.max() > nominal + 0.95 * swing
    assert not np.allclose(peaks[7], peaks[8])  # each seed its own phase errors


def test_form_errors_largest_deviation_is_uniform_up_to_cam_form():
    from optdesign.design.yield_ import draw_form_errors

    pr = _problem(cam_form=0.01, cam_form_harmonics=6)
    a, b = draw_form_errors(pr, 6, 500, seed=3)
    phi = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    k = np.arange(2, 7)
    dev = np.abs(np.cos(np.outer(phi, k)) @ a[2:7] + np.sin(np.outer(phi, k)) @ b[2:7]).max(axis=0)
    assert dev.max() <= 0.01 + 1e-12 and dev.min() < 0.001 and abs(np.median(dev) - 0.005) < 0.001  # U(0, 10 um)
    assert not a[:2].any() and not b[:2].any()  # no mean radius or centre offset: those are r1's and the assembly's


def test_the_cam_monte_carlos_builds_are_the_draw_of_its_seed():
    from optdesign.design.yield_ import cam_monte_carlo
    from optdesign.geometry.support import FourierSupport

    pr = _problem()
    circle = FourierSupport(np.array([TABLE2.r1, 0.0]), np.array([0.0, 0.0]))
    y = cam_monte_carlo(pr, circle, TABLE2, samples=100, seed=5)
    left, right = draw_parts(TABLE2, pr, 100, seed=5)
    assert np.array_equal(y.builds.P, left) and np.array_equal(y.builds.PR, right)
