import numpy as np
import pytest

from optdesign.design.constraints import constraints_for, eq14_stroke_deg, evaluate, theta_allow_max_deg
from optdesign.model import Design, simulate


def test_every_constraint_carries_a_name_and_an_article_equation(ye2023):
    cons = constraints_for(ye2023)
    names = [c.name for c in cons]
    assert len(names) == len(set(names))
    assert all(c.equation.startswith("Eq") for c in cons)
    assert {"bearing_width", "roller_width", "span", "collision", "wingtip_clearance",
            "flapping_span", "roller_min", "bearing_min", "stroke_min", "stroke_max"} <= set(names)


def test_table2_clearance_reading_gives_197_6_degrees(ye2023):
    # The article rounds to 0.1 deg: we get 197.639 and 138.347 (errors 0.039, 0.047).
    assert theta_allow_max_deg(ye2023, 10.15, 1.2) == pytest.approx(197.6, abs=0.05)
    assert 0.7 * theta_allow_max_deg(ye2023, 10.15, 1.2) == pytest.approx(138.3, abs=0.05)


def test_table2_margins(ye2023, table2):
    rows = {r["name"]: r for r in evaluate(ye2023, table2)}
    assert rows["bearing_width"]["margin"] == pytest.approx(7.5 - 7.2, abs=1e-12)
    assert rows["collision"]["margin"] == pytest.approx(0.75 * 10.15 - 4.8, abs=1e-12)
    # From the article's rounded 197.6 deg and our 159.34 deg: 8.62; we get
    # 8.655 (the article's 0.05 deg rounding times 0.85, plus the stroke's).
    assert rows["wingtip_clearance"]["margin"] == pytest.approx(0.85 * 197.6 - 159.34, abs=0.1)
    assert not any(r["violated"] for r in rows.values())


def test_eq14_fast_model_agrees_with_the_exact_model_near_table2():
    """Eq. 14 was fitted by the article near Table 2 (r3 = 1.785, d = 10.15):
    within 0.12 deg there, over k_r from 1.1 to 1.8: the worst error today is
    0.038 deg, so the tolerance is about 3x it."""
    for kr in np.linspace(1.1, 1.8, 8):
        exact = np.degrees(simulate(Design(kr * 1.285, 1.285, 1.785, 10.15, 40), 720).stroke_left)
        assert eq14_stroke_deg(kr * 1.285, 1.285) == pytest.approx(exact, abs=0.12)


def test_eq14_drifts_where_it_was_not_fitted():
    """It knows nothing of r3: with a point bearing the stroke is 2 r0 / r1 exactly."""
    exact = np.degrees(simulate(Design(1.7, 1.2, 0.0, 10.15, 40), 720).stroke_left)
    assert exact - eq14_stroke_deg(1.7, 1.2) > 2.0
