"""The design search finds known optima and fails honestly."""

import numpy as np
import pytest
from scipy.optimize import brentq

from optdesign.design.constraints import evaluate
from optdesign.design.search import search
from optdesign.model import Design, simulate


def stroke_deg(r0, r1, r3, d):
    return np.degrees(simulate(Design(r0, r1, r3, d, 2 * d + 20), 360).stroke_left)


def test_min_width_optimum_is_the_hand_derived_vertex(ye2023):
    """Width 2 (r0 + r3): r3 and r1 at their minima (smaller r1 needs less r0),
    d at the span limit (stroke grows with d), stroke at its lower limit."""
    r = search(ye2023, "min_width")
    assert r.success
    d = ye2023.envelope.D_span / 2 - 0.8
    r0 = brentq(lambda r0: stroke_deg(r0, 0.8, 0.8, d) - 159.0, 1.0, 1.3, xtol=1e-12)
    got = r.design
    # IPOPT's optimum against the vertex, today: r1, r3 3e-12 and 4.5e-12, d 9.9e-9
    # (IPOPT's tolerance), r0 1.4e-11, width 3.6e-11 mm; tolerances about 3x.
    assert (got.r1, got.r3, got.d) == pytest.approx((0.8, 0.8, d), abs=3e-8)
    assert got.r0 == pytest.approx(r0, abs=5e-10)  # the solved design is taken at 1e-9 mm
    assert r.objective["value"] == pytest.approx(2 * (r0 + 0.8), abs=2.1e-9)


def test_min_mismatch_optimum_is_the_vertex_of_its_four_active_constraints(ye2023):
    """Peak stuck/slack ~ r0^2 / d: smallest r0 (via smallest r1), largest d,
    and a large bearing (it lowers the peak) up to the width limit."""
    r = search(ye2023, "min_mismatch")
    assert r.success, r.message
    active = {row["name"] for row in r.constraints if row["active"]}
    assert active == {"bearing_width", "span", "roller_min", "stroke_min"}
    d = 12.5 - 0.8
    r0 = brentq(lambda r0: stroke_deg(r0, 0.8, 3.75 - r0, d) - 159.0, 1.0, 1.3, xtol=1e-12)
    # Today 2.0e-12 and 3.7e-10 mm from the vertex; tolerances about 3x.
    assert r.design.r0 == pytest.approx(r0, abs=5e-10)  # the solved design is taken at 1e-9 mm
    assert r.design.r3 == pytest.approx(3.75 - r0, abs=1.2e-9)
    base = 1e3 * simulate(Design(**ye2023.design.model_dump())).stuck_slack_peak
    assert r.objective["value"] < 0.5 * base


def test_every_reported_optimum_meets_the_exact_constraints(ye2023):
    for objective in ("min_mismatch", "max_margin", "min_width", "max_stroke"):
        r = search(ye2023, objective)
        assert r.success, objective
        assert not any(row["violated"] for row in evaluate(ye2023, r.design, objective))


def test_max_stroke_is_limited_by_wingtip_clearance(ye2023):
    """The largest stroke is redundancy x Eq. 8's allowed angle at the optimum's
    d and r1, written out here, and it is the stroke the model simulates."""
    r = search(ye2023, "max_stroke")
    assert r.success
    binding = {row["name"] for row in r.constraints if row["active"]}
    assert "wingtip_clearance" in binding
    q, w = r.design, ye2023.wing
    allowed = 360.0 - 2.0 * np.degrees(np.arccos(q.d / (w.length + q.r1)))  # Eq. 8, tip-mirror reading
    # measured: 170.4119 deg both ways, 1.6e-9 deg apart (IPOPT's tolerance on the active rule)
    assert r.objective["value"] == pytest.approx(w.redundancy * allowed, abs=1e-6)
    assert r.objective["value"] == pytest.approx(np.degrees(simulate(q).stroke_left), abs=1e-9)


def test_full_rule_at_redundancy_0_7_is_infeasible_and_says_why(ye2023):
    """Table 1's redundancy 0.7 with Eq. 8's tip-mirror reading allows at most
    0.7 * theta_allow_max, largest with d at the span limit (r1 = 0.8, d = 11.7):
    0.7 * 200.5 = 140.3 deg, while the stroke must reach 159."""
    problem = ye2023.model_copy(update={"wing": ye2023.wing.model_copy(update={"redundancy": 0.7})})
    r = search(problem)
    assert not r.success
    broken = {row["name"]: -row["margin"] for row in r.violated()}
    assert set(broken) == {"wingtip_clearance"}
    allowed = 0.7 * (360 - 2 * np.degrees(np.arccos(11.7 / (65 + 0.8))))
    assert broken["wingtip_clearance"] == pytest.approx(159.0 - allowed, abs=1.5e-7)  # 8.8e-8 deg (design at 1e-9 mm)
    assert "wingtip_clearance (Eqs. 7-8" in r.message and "violated by 18.66" in r.message


def test_deterministic(ye2023):
    a, b = search(ye2023), search(ye2023)
    assert a.design == b.design and a.iterations == b.iterations


def test_fast_stroke_model_searches_on_eq14_and_reports_the_exact_stroke(ye2023):
    from optdesign.design.optimize import assess

    fast = ye2023.model_copy(update={"stroke": ye2023.stroke.model_copy(update={"model": "fast"})})
    r = search(fast)
    assert r.success
    rows = {row["name"]: row for row in r.constraints}
    eq14 = 112.5 * r.design.r0 / r.design.r1 + 0.3
    assert rows["stroke_min"]["value"] == pytest.approx(eq14, abs=1e-9)
    f = assess(fast, r.design, "min_mismatch").figures()
    assert f["stroke_in_constraints_deg"] == pytest.approx(eq14, abs=1e-9)
    assert f["stroke_deg"] == pytest.approx(stroke_deg(*(getattr(r.design, n) for n in ("r0", "r1", "r3", "d"))), abs=1e-6)
    assert abs(f["stroke_deg"] - eq14) > 0.3  # why `exact` is the default


def test_a_failed_search_whose_best_point_is_beyond_the_model_is_a_solver_failure():
    """No start converges and the least-violating design turns a full turn
    (beyond the closure model): the search fails and says so; it is not an
    error of the problem file, whose design is valid (found by a hostile user:
    exit 2 naming the file, no failure.json)."""
    from optdesign.problem.load import parse_problem

    problem = parse_problem({
        "name": "maxs", "design": {"r0": 3.0, "r1": 1.2, "r3": 1.9, "d": 20, "L": 60},
        "envelope": {"D_width": 20, "D_span": 60, "D_flapping_span": 400}, "wing": {"clearance_reading": "none"},
        "stroke": {"target_deg": 300, "tolerance_deg": None}, "objective": "max_stroke",
        "solver": {"starts": 1, "nodes": 30}}, "maxs")
    r = search(problem)
    assert not r.success
    assert "no feasible design" in r.message and "full turn or more" in r.message
