"""The robust search's verdict is the full Monte Carlo's, never the quick
sample's; a cam's form errors are drawn for each roller on its own (issue 27,
claims that no test could fail)."""

from types import SimpleNamespace

import numpy as np
import pytest

import optdesign.design.robust as robust
from optdesign.design.robust import Point, robust_search
from optdesign.model import Design
from optdesign.problem.load import parse_problem
from tests.conftest import TABLE2


def mc(value, samples):
    return SimpleNamespace(value=value, interval=(value - 0.01, value + 0.01), samples=samples,
                           limiting=lambda: ("stroke", value))


class Search:
    """The search's side, made up: its smallest passing k, judged on a quick sample of 500."""

    def __init__(self, problem, points):
        self.problem, self.points, self.iterations, self.nominal, self.quick = problem, list(points), 0, None, 500

    def smallest_k(self, target):
        return (self.points.pop(0), 1.0) if self.points else (None, 1.0)

    def history(self):
        return []


@pytest.fixture
def problem():
    return parse_problem({"name": "p", "design": TABLE2, "tolerances": {"samples": 20000, "yield": 0.95}})


def point(k, r0, quick):
    return Point(k, Design(r0, 1.2, 1.9, 10.15, 34.7), 1.0, mc(quick, 500), 20.0)


def test_the_verdict_is_the_full_monte_carlo_not_the_quick_sample(problem, monkeypatch):
    """k = 1 passes on the quick sample (96 %) but not on the 20,000 (94 %): the search goes on,
    and k = 1.5 (95 % on all of them, the target itself) is the robust design, with that verdict."""
    full = {1.70: 0.94, 1.71: 0.95}
    calls = []
    monkeypatch.setattr(robust, "monte_carlo", lambda p, d, n: calls.append(n) or mc(full[round(d.r0, 2)], n))
    first, second = point(1.0, 1.70, 0.96), point(1.5, 1.71, 0.96)
    found = robust_search(problem, None, searcher=Search(problem, [first, second]))
    assert calls == [20000, 20000]
    assert found.success and found.point.k == 1.5 and found.point.mc.value == 0.95
    assert found.point.mc.samples == 20000 and first.mc.value == 0.94  # the full sample's no is kept


def test_no_verdict_no_robust_design(problem, monkeypatch):
    monkeypatch.setattr(robust, "monte_carlo", lambda p, d, n: mc(0.949, n))
    found = robust_search(problem, None, searcher=Search(problem, [point(1.0, 1.70, 0.99)]))
    assert not found.success and found.point is None


def test_form_errors_are_drawn_for_each_roller_on_its_own():
    """With a 10 um form tolerance, build i's left and right profiles get different, uncorrelated
    harmonics 2..8, each at most 10 um off in the normal direction (the bearing's own errors are shared)."""
    from optdesign.design.yield_ import cam_monte_carlo
    from optdesign.geometry.support import FourierSupport

    p = parse_problem({"name": "p", "design": TABLE2, "tolerances": {"cam_form": 0.01, "cam_form_harmonics": 8}})
    circle = FourierSupport(np.array([1.2]), np.array([0.0]))
    y = cam_monte_carlo(p, circle, Design(**TABLE2), samples=200)
    AL, BL, AR, BR = y.coefficients
    left, right = AL[2:9], AR[2:9]
    assert np.all(left != 0) and np.all(right != 0)
    r = np.corrcoef(left[0], right[0])[0, 1]
    assert abs(r) < 0.3, r  # 200 independent pairs: |r| > 0.3 has odds below 1e-5
    phi = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    k = np.arange(2, 9)
    for A, Bc in ((AL, BL), (AR, BR)):
        dev = np.cos(np.outer(phi, k)) @ A[2:9] + np.sin(np.outer(phi, k)) @ Bc[2:9]
        assert np.max(np.abs(dev)) <= 0.01 + 1e-12
