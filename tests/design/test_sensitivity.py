import pytest

from optdesign.design.sensitivity import sensitivities
from optdesign.model import simulate


def test_stroke_ranking_of_the_article(table2):
    """Section 4: roller radius and bearing-centre radius change the stroke
    strongly; bearing radius and roller distance weakly."""
    s = {n: abs(v["stroke_deg_per_mm"]) for n, v in sensitivities(table2).items()}
    # "Strongly" and "weakly" are the article's words, not numbers: today the
    # weakest strong one is 29x the strongest weak one; 10x is the claim tested.
    assert min(s["r0"], s["r1"]) > 10 * max(s["r3"], s["d"])
    # Eq. 14's slope over r1: 93.75 deg/mm; exact 93.62, off by 0.14 %.
    assert s["r0"] == pytest.approx(112.5 / 1.2, rel=0.004)


@pytest.mark.parametrize("name", ["r0", "r1", "r3", "d"])
def test_exact_derivatives_match_finite_differences(table2, name):
    exact = sensitivities(table2)[name]
    h = 1e-5
    up = simulate(table2.with_(**{name: getattr(table2, name) + h}), 720)
    dn = simulate(table2.with_(**{name: getattr(table2, name) - h}), 720)
    fd_peak = 1e3 * (up.stuck_slack_peak - dn.stuck_slack_peak) / (2 * h)
    fd_stroke = 57.29577951308232 * (up.stroke_left - dn.stroke_left) / (2 * h)
    # Central differences at h = 1e-5 mm differ from the exact derivatives by
    # at most 1.7e-7 um/mm (peak) and 2.2e-8 deg/mm (stroke) today, over all
    # four variables: the tolerances are 3x those.
    assert exact["stuck_slack_um_per_mm"] == pytest.approx(fd_peak, abs=5e-7)
    assert exact["stroke_deg_per_mm"] == pytest.approx(fd_stroke, abs=7e-8)
