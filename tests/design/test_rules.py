"""Rules that no other test ran: the clearance readings, the string-length
rule, the max_margin objective's value, units, and the region slices' tie of
d to the span limit. Expected values are worked by hand from the problem."""

import numpy as np
import pytest

from optdesign.design.candidates import STRING_ALLOWANCE, string_length
from optdesign.design.constraints import constraints_for, evaluate
from optdesign.design.figures import slice_margins, ties_d_to_span
from optdesign.design.objectives import objective_value


def with_wing(problem, **changes):
    return problem.model_copy(update={"wing": problem.wing.model_copy(update=changes)})


def test_fixed_clearance_reading_uses_the_given_angle(ye2023, table2):
    problem = with_wing(ye2023, clearance_reading="fixed", theta_allow_max_deg=190.0)
    rows = {r["name"]: r for r in evaluate(problem, table2)}
    w = rows["wingtip_clearance"]
    assert w["bound"] == pytest.approx(0.85 * 190.0, abs=1e-12)  # d and r1 play no part
    assert w["margin"] == pytest.approx(0.85 * 190.0 - w["value"], abs=1e-12)
    assert w["value"] == pytest.approx(159.34, abs=0.01)  # the stroke


def test_no_clearance_reading_drops_the_rule(ye2023, table2):
    problem = with_wing(ye2023, clearance_reading="none")
    names = [c.name for c in constraints_for(problem)]
    assert "wingtip_clearance" not in names
    assert len(names) == len(constraints_for(ye2023)) - 1


def test_units_and_senses_of_every_constraint(ye2023):
    deg = {"wingtip_clearance", "stroke_min", "stroke_max"}
    for c in constraints_for(ye2023):
        assert c.unit == ("deg" if c.name in deg else "mm"), c.name
        assert c.sense == (">=" if c.name in {"roller_min", "bearing_min", "stroke_min"} else "<="), c.name
        assert c.kind == {"stroke_min": "requirement", "stroke_max": "requirement",
                          "string_reaches": "closure"}.get(c.name, "sizing"), c.name


def test_max_stroke_drops_the_upper_stroke_limit(ye2023, table2):
    names = {c.name for c in constraints_for(ye2023, "max_stroke")}
    assert "stroke_min" in names and "stroke_max" not in names
    assert "stroke_max" not in {r["name"] for r in evaluate(ye2023, table2, "max_stroke")}


def test_max_margin_value_is_the_smallest_normalised_sizing_margin(ye2023, table2):
    """Table 2 in ye2023: bearing width (7.5 - 2 (1.7 + 1.9)) / 7.5 = 0.04 is
    the smallest of the sizing margins; next come flapping span
    (160 - 2 (65 + 10.15 + 1.2)) / 160 = 0.0456 and wingtip clearance; the
    stroke margins (requirements, 0.0019) do not count."""
    assert objective_value(ye2023, "max_margin", table2) == pytest.approx(0.3 / 7.5, abs=1e-12)
    rows = {r["name"]: r for r in evaluate(ye2023, table2, "max_margin")}
    assert rows["flapping_span"]["normalised_margin"] == pytest.approx(7.3 / 160, abs=1e-12)
    assert rows["stroke_min"]["normalised_margin"] < 0.04


def test_string_length_keeps_the_baseline_or_reaches_with_an_allowance(ye2023):
    """Point bearing: the shortest string is 2 sqrt((d + r0)^2 - r1^2)."""
    b = ye2023.bounds.L
    assert (b.lower, b.upper) == (20.0, 40.0)
    assert string_length(ye2023, 1.7, 1.2, 0.0, 10.15) == 34.7  # 23.58 mm needed: the baseline's L
    short = ye2023.model_copy(update={"design": ye2023.design.model_copy(update={"L": 20.0})})
    need = 2 * np.sqrt((12.0 + 3.0) ** 2 - 1.2**2)  # 29.904 mm > 20
    assert string_length(short, 3.0, 1.2, 0.0, 12.0) == pytest.approx(need + STRING_ALLOWANCE, abs=1e-12)
    assert STRING_ALLOWANCE == 1.0
    assert 2 * np.sqrt(23.0**2 - 1.2**2) > 40.0  # d = 20 needs more than bounds.L allows: clipped
    assert string_length(short, 3.0, 1.2, 0.0, 20.0) == 40.0
    high = short.model_copy(update={"bounds": short.bounds.model_copy(update={"L": b.model_copy(update={"lower": 35.0})})})
    assert string_length(high, 3.0, 1.2, 0.0, 12.0) == 35.0  # and up to its lower end


def test_region_slices_tie_d_to_the_span_only_where_it_binds(ye2023):
    span = ye2023.envelope.D_span
    at_limit = {"r0": 1.2, "r1": 0.8, "r3": 2.5, "d": span / 2 - 0.8}
    inside = dict(at_limit, d=at_limit["d"] - 0.5)
    assert ties_d_to_span(ye2023, at_limit, "r0", "r1")
    assert ties_d_to_span(ye2023, at_limit, "r1", "r3")
    assert not ties_d_to_span(ye2023, at_limit, "r0", "d")  # d on an axis
    assert not ties_d_to_span(ye2023, at_limit, "r0", "r3")  # r1 fixed: nothing to follow
    assert not ties_d_to_span(ye2023, inside, "r0", "r1")
    X, Y, stroke, margins, _ = slice_margins(ye2023, "min_mismatch", at_limit, "r0", "r1", n=9)
    closes = np.isfinite(stroke)
    assert closes.sum() > 20
    # d = D_span/2 - r1 everywhere: the span constraint holds with equality.
    np.testing.assert_allclose(margins["span"][closes], 0.0, rtol=0, atol=1e-12)
    X, Y, stroke, margins, _ = slice_margins(ye2023, "min_mismatch", inside, "r0", "r1", n=9)
    closes = np.isfinite(stroke)
    np.testing.assert_allclose(margins["span"][closes], span - 2 * (inside["d"] + Y[closes]), rtol=0, atol=1e-12)


def test_constraint_texts_state_the_article_rules(ye2023):
    """What reports and failure messages print, for ye2023 (Table 1's
    envelope, redundancy 0.85, stroke 160 +- 1 deg, bounds.L up to 40)."""
    texts = {c.name: (c.equation, c.text) for c in constraints_for(ye2023)}
    assert texts == {
        "bearing_width": ("Eq. 10", "2 (r0 + r3) <= D_width"),
        "roller_width": ("Eq. 10", "2 r1 <= D_width"),
        "span": ("Eq. 10", "2 (d + r1) <= D_span"),
        "collision": ("Eq. 10", "r0 + r3 + r1 <= 0.75 d"),
        "wingtip_clearance": ("Eqs. 7-8", "stroke <= 0.85 theta_allow_max (tip_mirror)"),
        "flapping_span": ("Eq. 9", "2 (l_w + d + r1) <= D_flapping_span"),
        "roller_min": ("Eq. 12", "r1 >= 0.8"),
        "bearing_min": ("Eq. 12", "r3 >= 0.8"),
        "stroke_min": ("Eq. 11", "stroke >= 159 deg"),
        "stroke_max": ("Eq. 11", "stroke <= 161 deg"),
        "string_reaches": ("Eqs. 1, 4", "shortest string that reaches <= 40"),
    }


def test_every_row_of_evaluate_by_hand(ye2023, table2):
    rows = {r["name"]: r for r in evaluate(ye2023, table2)}
    r = rows["roller_min"]  # a ">=" row: margin = value - bound
    assert (r["value"], r["bound"], r["margin"]) == pytest.approx((1.2, 0.8, 0.4), abs=1e-12)
    assert r["normalised_margin"] == pytest.approx(0.4, abs=1e-12)  # scale 1 mm
    assert r["sense"] == ">=" and r["unit"] == "mm" and r["kind"] == "sizing"
    assert r["equation"] == "Eq. 12" and r["text"] == "r1 >= 0.8"
    assert not r["active"] and not r["violated"]
    s = rows["stroke_min"]
    assert s["value"] == pytest.approx(159.338, abs=5e-4) and s["bound"] == 159.0
    assert s["normalised_margin"] == pytest.approx(s["margin"] / 180.0, abs=1e-15)
    reach = rows["string_reaches"]
    assert reach["value"] == pytest.approx(30.2394086, abs=1e-7)  # rebuilt by hand in test_design_errors


def test_a_stroke_short_by_a_thousandth_of_a_degree_is_active_not_violated(ye2023, table2):
    """Normalised by 180 deg, 1e-3 deg is 5.6e-6 < ACTIVE_TOL = 1e-5: active;
    1e-2 deg (5.6e-5) is violated."""
    from scipy.optimize import brentq

    from optdesign.model import simulate

    def at(stroke):
        r0 = brentq(lambda r0: np.degrees(simulate(table2.with_(r0=r0), 720).stroke_left) - stroke, 1.6, 1.75, xtol=1e-14)
        return {r["name"]: r for r in evaluate(ye2023, table2.with_(r0=r0))}["stroke_min"]

    near = at(159.0 - 1e-3)
    assert near["margin"] == pytest.approx(-1e-3, abs=1e-9)
    assert near["active"] and not near["violated"]
    far = at(159.0 - 1e-2)
    assert far["violated"] and not far["active"]
    inside = at(159.0 + 1e-2)
    assert not inside["violated"] and not inside["active"]


def test_without_a_stroke_section_the_baseline_stroke_is_required_within_half_a_degree(ye2023, table2):
    from optdesign.design.constraints import required_stroke

    problem = ye2023.model_copy(update={"stroke": None})
    target, tol = required_stroke(problem)
    assert target == pytest.approx(159.338, abs=5e-4) and tol == 0.5
    rows = {r["name"]: r for r in evaluate(problem, table2)}
    assert rows["stroke_min"]["margin"] == pytest.approx(0.5, abs=1e-9)
    assert rows["stroke_max"]["margin"] == pytest.approx(0.5, abs=1e-9)


def test_fast_stroke_model_judges_by_eq14(ye2023, table2):
    from optdesign.design.constraints import design_quantities

    fast = ye2023.model_copy(update={"stroke": ye2023.stroke.model_copy(update={"model": "fast"})})
    assert design_quantities(fast, table2).stroke_deg == pytest.approx(112.5 * 1.7 / 1.2 + 0.3, abs=1e-12)
    assert design_quantities(ye2023, table2).stroke_deg == pytest.approx(159.338, abs=5e-4)


def test_table2_values_bounds_and_normalised_margins_by_hand(ye2023, table2):
    """Table 2 in ye2023 (D_width 7.5, D_span 25, D_flapping_span 160,
    l_w 65, collision margin 0.75, minima 0.8, bounds.L up to 40). Each
    margin is normalised by the constraint's natural size: the envelope
    dimension, D_span / 2 for the collision rule, 1 mm for the minima,
    180 deg for angles, the L bound for the string."""
    from optdesign.model import simulate

    stroke = float(np.degrees(simulate(table2, 720).stroke_left))
    allow = 0.85 * (360 - 2 * np.degrees(np.arccos(10.15 / 66.2)))
    need = 30.239408608822615  # rebuilt by hand in test_design_errors
    expected = {  # name: (value, bound, scale)
        "bearing_width": (7.2, 7.5, 7.5),
        "roller_width": (2.4, 7.5, 7.5),
        "span": (22.7, 25.0, 25.0),
        "collision": (4.8, 0.75 * 10.15, 12.5),
        "wingtip_clearance": (stroke, allow, 180.0),
        "flapping_span": (152.7, 160.0, 160.0),
        "roller_min": (1.2, 0.8, 1.0),
        "bearing_min": (1.9, 0.8, 1.0),
        "stroke_min": (stroke, 159.0, 180.0),
        "stroke_max": (stroke, 161.0, 180.0),
        "string_reaches": (need, 40.0, 40.0),
    }
    rows = {r["name"]: r for r in evaluate(ye2023, table2)}
    assert set(rows) == set(expected)
    for name, (value, bound, scale) in expected.items():
        r = rows[name]
        margin = value - bound if r["sense"] == ">=" else bound - value
        got = (r["value"], r["bound"], r["margin"], r["normalised_margin"])
        assert got == pytest.approx((value, bound, margin, margin / scale), abs=1e-10), name


def test_a_stroke_without_tolerance_is_only_a_minimum(ye2023, table2):
    problem = ye2023.model_copy(update={"stroke": ye2023.stroke.model_copy(update={"tolerance_deg": None})})
    rows = {r["name"]: r for r in evaluate(problem, table2)}
    assert "stroke_max" not in rows
    assert rows["stroke_min"]["bound"] == 160.0
