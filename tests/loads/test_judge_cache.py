"""Each (roller, load model, nodes) is solved and judged once per process
(loads.run.solve_loads): the same point again is the kept solve, under the
caller's problem and label; any other point, design or cam is solved anew and
is that point's own answer."""

from types import SimpleNamespace

import numpy as np
import pytest

from optdesign.errors import SolveFailed
from optdesign.geometry.support import FourierSupport
from optdesign.loads import run
from optdesign.loads.rollers import CamRoller, CircleRoller
from optdesign.model import Design

PROBLEM = SimpleNamespace(name="cache", loads=SimpleNamespace(operating=SimpleNamespace(nodes=120)))  # few: the keeping is checked
TABLE2 = Design(1.7, 1.2, 1.9, 10.15, 34.7)


@pytest.fixture()
def counted(monkeypatch):
    """solve_loads with an empty store and its judge counted."""
    monkeypatch.setattr(run, "_SOLVED", {})
    calls, judge = [], run.judge

    def counting(roller, m, p, turns):
        calls.append((roller.key(), m.frequency, m.k))
        return judge(roller, m, p, turns)

    monkeypatch.setattr(run, "judge", counting)
    return calls


def stroke(r) -> float:
    return float(np.degrees(np.ptp(r.judged.x[0])))


def test_the_same_point_is_solved_once(counted, circle, model):
    first = run.solve_loads(PROBLEM, circle, model, "first")
    again = run.solve_loads(PROBLEM, CircleRoller(TABLE2), model.with_(extra={"label": 1}), "again")
    assert len(counted) == 1
    assert again.judged is first.judged and again.periodic is first.periodic
    assert again.which == "again" and again.model.extra == {"label": 1}  # the caller's own, not the kept one's


def test_another_point_or_design_is_its_own_solve(counted, circle, model):
    base = run.solve_loads(PROBLEM, circle, model)
    faster = run.solve_loads(PROBLEM, circle, model.with_(frequency=12.0))
    stiffer = run.solve_loads(PROBLEM, circle, model.with_(k=1.25 * model.k))
    other = run.solve_loads(PROBLEM, CircleRoller(TABLE2.with_(r1=1.1)), model)
    assert len(counted) == 4
    strokes = [stroke(r) for r in (base, faster, stiffer, other)]
    assert min(abs(a - b) for i, a in enumerate(strokes) for b in strokes[i + 1:]) > 1e-3
    run._SOLVED.clear()  # each kept answer is the one a fresh process computes for its point
    for kept, m, rol in ((faster, model.with_(frequency=12.0), circle), (other, model, CircleRoller(TABLE2.with_(r1=1.1)))):
        assert stroke(run.solve_loads(PROBLEM, rol, m)) == pytest.approx(stroke(kept), abs=1e-9)


def test_a_kept_unjudged_point_is_still_refused(monkeypatch, counted, circle, model):
    """A point kept from a sweep (enforce=False) whose judge disagrees is SolveFailed for an enforcing caller."""
    monkeypatch.setattr(run, "JUDGE_BETA_DEG", 1e-9)
    monkeypatch.setattr(run, "JUDGE_REFINE", 0)
    r = run.solve_loads(PROBLEM, circle, model, enforce=False)
    assert not r.judged_ok
    with pytest.raises(SolveFailed, match="the loads judge"):
        run.solve_loads(PROBLEM, circle, model)
    assert len(counted) == 1  # judged once, then kept


def test_rollers_are_keyed_by_their_numbers():
    circle = CircleRoller(TABLE2)
    assert circle.key() == CircleRoller(Design(1.7, 1.2, 1.9, 10.15, 34.7)).key()
    assert circle.key() != CircleRoller(TABLE2.with_(d=10.15 + 1e-9)).key()
    assert CircleRoller(TABLE2, p=list(TABLE2.as_dict().values())).key() is None  # symbols: never kept
    cam = CamRoller(FourierSupport.circle(1.2, 6), TABLE2, 34.7)
    assert cam.key() == CamRoller(FourierSupport.circle(1.2, 6), TABLE2, 34.7).key()
    assert cam.key() != CamRoller(FourierSupport.circle(1.2, 6, dx=1e-4), TABLE2, 34.7).key()
    assert cam.key() != CamRoller(FourierSupport.circle(1.2, 6), TABLE2, 34.8).key()
    assert cam.key() != circle.key()


def test_a_rollers_jets_are_made_once_and_are_its_own(monkeypatch):
    """periodic.kept: one roller's jets on a grid are made once; another design's are its own
    (the collocation's jets of a kept entry equal a fresh jets() of that roller)."""
    from optdesign.loads import periodic
    from optdesign.loads.model import jets
    from optdesign.model.kinematics import crank_grid

    monkeypatch.setattr(periodic, "_KEPT", {})
    made = []

    def make(roller):
        made.append(roller.key())
        return np.asarray(jets(roller, crank_grid(40)))

    a, b = CircleRoller(TABLE2), CircleRoller(TABLE2.with_(r1=1.1))
    first = periodic.kept(a, ("nodes", 40), lambda: make(a))
    assert periodic.kept(CircleRoller(TABLE2), ("nodes", 40), lambda: make(a)) is first
    other = periodic.kept(b, ("nodes", 40), lambda: make(b))
    assert made == [a.key(), b.key()]
    assert np.array_equal(first, np.asarray(jets(a, crank_grid(40))))
    assert np.array_equal(other, np.asarray(jets(b, crank_grid(40)))) and not np.allclose(first, other)
    symbols = CircleRoller(TABLE2, p=list(TABLE2.as_dict().values()))
    periodic.kept(symbols, ("nodes", 40), lambda: made.append("each time"))
    periodic.kept(symbols, ("nodes", 40), lambda: made.append("each time"))
    assert made[2:] == ["each time", "each time"]


def test_a_refinement_stops_at_finest_and_finest_keys_the_solve(monkeypatch, counted, circle, model):
    """A judge that always disagrees: solve_loads refines 120 -> 240 -> 480 by default (PROBLEM's
    nodes), to 240 at finest=240 (a sweep point started finer stays within a sweep's nodes); the
    two are kept apart."""
    monkeypatch.setattr(run, "JUDGE_BETA_DEG", 1e-9)
    capped = run.solve_loads(PROBLEM, circle, model, enforce=False, finest=240)
    full = run.solve_loads(PROBLEM, circle, model, enforce=False)
    assert capped.periodic.alpha.size == 240 and full.periodic.alpha.size == 480
    assert len(counted) == 2 + 3
