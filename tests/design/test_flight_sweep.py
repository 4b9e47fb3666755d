"""The flight page's sweep (design.loaded.flight_sweep): every other grid
frequency first, then the grid's points wherever the stroke bends or the judge's
verdict changes; where it is straight the skipped points lie on the drawn line."""

from types import SimpleNamespace

import numpy as np
import pytest

from optdesign.design import loaded
from optdesign.loads import run

GRID = loaded.FLIGHT_SWEEP_HZ  # 2, 3, ..., 25 Hz
PROBLEM = SimpleNamespace(name="sweep")


def staged(monkeypatch, stroke_of, ok_of=lambda f: True):
    """solve_loads replaced: the judged stroke at f is stroke_of(f) [deg]; the solves are recorded."""
    solved = []

    def solve_loads(problem, roller, m, which, x0=None, enforce=True):
        solved.append(m.frequency)
        return SimpleNamespace(judged=SimpleNamespace(x=np.array([[0.0, np.radians(stroke_of(m.frequency))]])),
                               judged_ok=ok_of(m.frequency), periodic=SimpleNamespace(x=np.ones((2, 4))), model=m)

    monkeypatch.setattr(run, "solve_loads", solve_loads)
    monkeypatch.setattr(run, "load_model", lambda problem, drive, f: SimpleNamespace(frequency=f))
    return solved


def strokes(rs):
    return [float(np.degrees(np.ptp(r.judged.x[0]))) for r in rs]


def test_a_straight_stroke_is_solved_at_every_other_frequency(monkeypatch):
    solved = staged(monkeypatch, lambda f: 150.0 + 0.8 * f + 0.01 * f * f)
    rs = loaded.flight_sweep(PROBLEM, None, "x")
    assert solved == [2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0, 18.0, 20.0, 22.0, 24.0, 25.0]
    assert [r.model.frequency for r in rs] == solved  # in frequency order
    between = np.interp(GRID, solved, strokes(rs))  # the page's line through them, at the full grid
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
