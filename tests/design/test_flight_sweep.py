"""The flight page's sweep (design.loaded.flight_sweep): every other grid
frequency first, then the grid's points wherever the stroke bends or the judge's
verdict changes; where it is straight the skipped points lie on the drawn line."""

from types import SimpleNamespace

import numpy as np
import pytest

from optdesign.design import loaded
from optdesign.loads import periodic, run

GRID = loaded.FLIGHT_SWEEP_HZ  # 2, 3, ..., 25 Hz
OPERATING_NODES = 360
PROBLEM = SimpleNamespace(name="sweep", loads=SimpleNamespace(operating=SimpleNamespace(nodes=OPERATING_NODES)))


def staged(monkeypatch, stroke_of, ok_of=lambda f: True, needs=lambda f: OPERATING_NODES, starts=None,
           relaxation=lambda f: 1.0):
    """solve_loads replaced: the judged stroke at f is stroke_of(f) [deg], judged at the
    first of nodes, 2 nodes, ... that reaches needs(f), at most at ``finest``; the solves
    are recorded (and in ``starts`` the nodes each began at and whether from a neighbour).
    The wing relaxes in relaxation(f) turns."""
    solved = []

    def solve_loads(problem, roller, m, which, nodes=None, x0=None, enforce=True, finest=None):
        solved.append(m.frequency)
        if starts is not None:
            starts[m.frequency] = nodes, x0 is not None
        judged = nodes
        while judged < needs(m.frequency) and 2 * judged <= finest:
            judged *= 2
        return SimpleNamespace(judged=SimpleNamespace(x=np.array([[0.0, np.radians(stroke_of(m.frequency))]])),
                               judged_ok=ok_of(m.frequency), model=m,
                               periodic=SimpleNamespace(x=np.ones((2, judged)), alpha=np.zeros(judged)))

    monkeypatch.setattr(run, "solve_loads", solve_loads)
    monkeypatch.setattr(run, "load_model", lambda problem, drive, f: SimpleNamespace(frequency=f))
    monkeypatch.setattr(loaded, "load_model", lambda problem, drive, f: SimpleNamespace(frequency=f))
    monkeypatch.setattr(periodic, "relaxation_turns", lambda m: relaxation(m.frequency))
    return solved


def strokes(rs):
    return [float(np.degrees(np.ptp(r.judged.x[0]))) for r in rs]


def test_a_straight_stroke_is_solved_at_every_other_frequency(monkeypatch):
    solved = staged(monkeypatch, lambda f: 150.0 + 0.8 * f + 0.01 * f * f)
    rs = loaded.flight_sweep(PROBLEM, None, "x")
    assert solved == [25.0, 24.0, 22.0, 20.0, 18.0, 16.0, 14.0, 12.0, 10.0, 8.0, 6.0, 4.0, 2.0]  # from the top down
    assert [r.model.frequency for r in rs] == solved[::-1]  # in frequency order
    between = np.interp(GRID, solved[::-1], strokes(rs))  # the page's line through them, at the full grid
    assert np.max(np.abs(between - [150.0 + 0.8 * f + 0.01 * f * f for f in GRID])) < 0.05


def test_a_step_is_filled_at_the_full_grid(monkeypatch):
    step = lambda f: 152.0 + (6.0 if f >= 7.0 else 0.0) + 0.5 * f  # noqa: E731 (a resonance's jump at 6-7 Hz)
    solved = staged(monkeypatch, step)
    rs = loaded.flight_sweep(PROBLEM, None, "x")
    freqs = [r.model.frequency for r in rs]
    assert {5.0, 7.0, 9.0} <= set(freqs) and 3.0 not in freqs and 11.0 not in freqs
    assert freqs == sorted(freqs) and len(solved) == len(set(solved))
    assert strokes(rs) == pytest.approx([step(f) for f in freqs])
    between = np.interp(GRID, freqs, strokes(rs))
    assert np.max(np.abs(between - [step(f) for f in GRID])) <= loaded.FLIGHT_BEND_DEG  # only 6-7 Hz: the step itself


def test_a_change_of_verdict_is_filled(monkeypatch):
    staged(monkeypatch, lambda f: 160.0 + 0.5 * f, ok_of=lambda f: f < 19.0)
    freqs = [r.model.frequency for r in loaded.flight_sweep(PROBLEM, None, "x")]
    assert 19.0 in freqs and 17.0 not in freqs and 21.0 not in freqs


def test_a_point_starts_at_the_nodes_its_neighbour_was_judged_at(monkeypatch):
    """Below 5 Hz the judge needs 1440 nodes (ye2023-flight's circle at 2-4 Hz), at 5 Hz
    more than the 4 x 360 a sweep from 360 reaches: the points under the first that
    needed them start there, the fill at 5 Hz at its lower neighbour's, every other
    point at loads.operating.nodes; none is refined beyond 4 x 360 (as from 360).
    Started finer where the orbit attracts (below 3 Hz here), from the ODE's orbit."""
    starts = {}
    step = lambda f: 152.0 + (6.0 if f >= 7.0 else 0.0) + 0.5 * f  # noqa: E731 (fills 5, 7 and 9 Hz)
    needs = lambda f: 1440 if f < 5.0 else (2880 if f == 5.0 else OPERATING_NODES)  # noqa: E731
    staged(monkeypatch, step, needs=needs, starts=starts, relaxation=lambda f: 0.1 * run.ATTRACTING * f * f)
    rs = loaded.flight_sweep(PROBLEM, None, "x")
    assert starts[25.0] == (OPERATING_NODES, False) and starts[6.0] == starts[7.0] == (OPERATING_NODES, True)
    assert starts[4.0] == (OPERATING_NODES, True) and starts[5.0] == (1440, True)
    assert starts[2.0] == (1440, False)  # attracting: solve_loads' own start (loads.run.attracted_start)
    judged = {r.model.frequency: r.periodic.alpha.size for r in rs}
    assert judged[2.0] == judged[5.0] == 4 * OPERATING_NODES and judged[6.0] == OPERATING_NODES
