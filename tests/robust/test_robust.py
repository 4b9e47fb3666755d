"""The robust design search: judged by Monte Carlo, never by the NLP's word."""

import numpy as np
import pytest

from optdesign.design.candidates import baseline_design
from optdesign.design.constraints import evaluate
from optdesign.design.propagation import first_order
from optdesign.design.robust import RobustSearch, robust_search
from optdesign.design.search import search
from optdesign.design.yield_ import monte_carlo
from optdesign.model import simulate
from optdesign.problem.load import parse_problem


@pytest.fixture(scope="module")
def ye_robust(ye2023):
    nominal = search(ye2023).design
    rs = RobustSearch(ye2023, nominal)
    return ye2023, nominal, rs, robust_search(ye2023, nominal, searcher=rs)


def test_robust_optimum_meets_the_target_on_fresh_builds(ye_robust):
    problem, _, _, r = ye_robust
    assert r.success, r.message
    target = problem.tolerances.target_yield
    assert r.point.mc.value >= target and r.point.mc.samples == problem.tolerances.samples
    # judged again on 20 000 other builds: within 3 standard errors (0.46 %) of the target
    again = monte_carlo(problem, r.point.design, seed=12345)
    assert again.value >= target - 3 * np.sqrt(target * (1 - target) / again.samples)


def test_robust_design_beats_table2_and_the_nominal_optimum_fails(ye_robust):
    problem, nominal, _, r = ye_robust
    table2 = 1e3 * simulate(baseline_design(problem)).stuck_slack_peak  # 269 um, the figure
    assert r.point.peak_um < table2
    assert monte_carlo(problem, nominal, 4000).value < 0.5  # it sits on three active constraints


def test_backoff_holds_every_margin_k_sigma_at_the_robust_optimum(ye_robust):
    # The NLP's back-off, checked by the numeric path: exact margins over sigma_g at the design.
    problem, _, rs, r = ye_robust
    fo = first_order(problem, r.point.design)["sigma"]
    rows = {row["name"]: row["margin"] for row in evaluate(problem, r.point.design)}
    ks = dict(zip(rs.names, rs.vector(r.point.k)))
    for name, sigma in fo.items():
        assert rows[name] >= ks[name] * sigma - 1e-7, name
    active = {n for n, s in fo.items() if abs(rows[n] - ks[n] * s) < 1e-6}
    # r3 and d barely move the peak: the envelope's back-offs are free, held at K_FREE;
    # the failure budget goes to the stroke band, centred, both sides binding.
    assert set(rs.free) == {"bearing_width", "span"} and rs.free == tuple(n for n in rs.names if n in rs.free)
    assert {"bearing_width", "span", "stroke_min", "stroke_max"} <= active


def test_more_yield_costs_more_peak(ye_robust):
    _, _, rs, _ = ye_robust
    low, high = rs.smallest_k(0.8)[0], rs.smallest_k(0.99)[0]
    assert low.mc.value >= 0.8 and high.mc.value >= 0.99
    assert low.k < high.k and low.peak_um < high.peak_um


def test_unreachable_yield_fails_naming_the_limiting_constraint():
    # +-0.1 mm on r0 and r1 moves the stroke by ~17 deg (1 sigma); the band is +-1 deg
    pr = parse_problem({"name": "t", "design": dict(r0=1.7, r1=1.2, r3=1.9, d=10.15, L=34.7),
                        "stroke": {"target_deg": 160.0, "tolerance_deg": 1.0}, "wing": {"redundancy": 0.85},
                        "solver": {"starts": 1},
                        "tolerances": {"r0": 0.1, "r1": 0.1, "samples": 2000, "yield": 0.99}})
    r = robust_search(pr, search(pr).design)
    assert not r.success and r.point is None
    assert "limits it" in r.message and "stroke_m" in r.message and "points short" in r.message


def test_a_studys_robust_design_is_the_robust_search_design(ye_robust):
    from optdesign.pipeline import Study

    problem, _, _, r = ye_robust
    assert Study(problem).design("robust") == r.point.design  # same seed, same searches
