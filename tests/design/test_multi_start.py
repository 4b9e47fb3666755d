"""The one multi-start loop (design/search.py), which the search and the robust search share."""

from types import SimpleNamespace

from optdesign import objectives_catalog
from optdesign.design import objectives, search
from optdesign.design.constraints import evaluate
from optdesign.model import ModelValidityError


def test_an_optimum_beyond_the_model_is_no_optimum(ye2023, table2, monkeypatch):
    """IPOPT's word that it converged does not count when the exact model cannot
    simulate the design (a stroke of a full turn): the start is tried, nothing is kept.
    The robust search goes through this loop too (it used to let the error escape)."""
    sol = SimpleNamespace(success=True, iterations=7, time_s=0.0, exit_status="Solve_Succeeded")
    monkeypatch.setattr(search, "solve_from", lambda *a: (sol, table2))

    def beyond(*a):
        raise ModelValidityError("stroke of a full turn")

    monkeypatch.setattr(search, "simulate", beyond)
    out = search.multi_start(ye2023, None, "min_mismatch", [{}, {}])
    assert out.best is None and out.tried == 2 and out.iterations == 14


def test_the_best_start_wins_by_the_exact_model(ye2023, table2, monkeypatch):
    """Of two feasible optima the one with the smaller exact peak stuck/slack is kept."""
    sol = SimpleNamespace(success=True, iterations=1, time_s=0.0, exit_status="Solve_Succeeded")
    pair = [table2.with_(r3=1.5), table2]
    assert not any(r["violated"] for d in pair for r in evaluate(ye2023, d, "min_mismatch"))
    designs = iter(pair)
    monkeypatch.setattr(search, "solve_from", lambda *a: (sol, next(designs)))
    out = search.multi_start(ye2023, None, "min_mismatch", [{}, {}])
    values = [objectives.objective_value(ye2023, "min_mismatch", d) for d in pair]
    assert values[0] != values[1]
    assert out.best.value == min(values) and out.best.design == pair[values.index(min(values))]


def test_every_catalog_objective_has_its_behaviour_and_no_other():
    assert set(objectives.OBJECTIVES) == set(objectives_catalog.NAMES)
    for name, row in objectives.OBJECTIVES.items():
        assert row.name == name and row.unit == objectives_catalog.INFO[name].unit
