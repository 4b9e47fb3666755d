"""The trade-off's targets reuse a point already solved: a target that a point at or
below its starting back-off meets is answered without a new robust solve, and
every answer is the one the search gives when it solves there anyway."""

from types import SimpleNamespace

import pytest

from optdesign.design import robust
from optdesign.design.robust import RobustSearch, tradeoff


def searcher(yield_of, monkeypatch):
    """A RobustSearch whose robust optimum at k is a stand-in: objective k, quick yield yield_of(k)."""
    rs = object.__new__(RobustSearch)
    rs.quick, rs.points, rs.calls = 1000, {}, []
    rs.problem = SimpleNamespace(tolerances=SimpleNamespace(tradeoff_yields=(0.5, 0.7, 0.8, 0.9, 0.95, 0.99, 0.999)))

    def at(k):
        k = round(float(k), 6)
        if k not in rs.points:
            rs.calls.append(k)
            passed = round(1000 * yield_of(k))
            rs.points[k] = robust.Point(k, None, 1.0 + k, SimpleNamespace(value=passed / 1000, samples=1000), 0.0)
        return rs.points[k]

    monkeypatch.setattr(rs, "at", at)
    return rs


@pytest.mark.parametrize("yield_of", [
    lambda k: 1.0,  # ye2023-flight: every k meets every target (a free back-off holds the design)
    lambda k: min(1.0, 0.6 + 0.15 * k),  # a yield that rises with k
    lambda k: 0.3 if k < 1.0 else 0.999,  # a step
])
def test_the_tradeoff_is_the_same_with_fewer_solves(yield_of, monkeypatch):
    reused = searcher(yield_of, monkeypatch)
    got = [(y, p and p.k) for y, p in tradeoff(reused)]
    fresh = searcher(yield_of, monkeypatch)
    monkeypatch.setattr(RobustSearch, "_met_by", lambda self, target, k: False)  # every target solves at its start
    want = [(y, p and p.k) for y, p in tradeoff(fresh)]
    assert got == want
    assert len(reused.calls) <= len(fresh.calls)


def test_a_met_target_makes_no_solve(monkeypatch):
    rs = searcher(lambda k: 1.0, monkeypatch)
    curve = tradeoff(rs)
    assert rs.calls == [0.0]  # the 0.5 target's k = 0; each later target is met there
    assert all(p.k == 0.0 for _, p in curve)
    fresh = searcher(lambda k: 1.0, monkeypatch)
    monkeypatch.setattr(RobustSearch, "_met_by", lambda self, target, k: False)
    tradeoff(fresh)
    assert len(fresh.calls) == 7  # 0.5 .. 0.999: seven distinct starting k
