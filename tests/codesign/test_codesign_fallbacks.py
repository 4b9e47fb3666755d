"""What the co-design stage does when a step after its NLP fails: a judge that
cannot run the NLP's design keeps the sequential route and says why, and an
answer whose shape fails the fine check is solved once more on the fine grid."""

import pytest

from optdesign.codesign import codesign
from optdesign.codesign import run as codesign_run
from tests.codesign.conftest import CIRCLE, ROBUST


def test_a_judge_that_cannot_run_the_nlps_design_keeps_the_sequential_route(small, monkeypatch):
    real = codesign_run.simulate_cam

    def simulate_cam(profile, design, points):
        if design != ROBUST:
            raise ValueError("the strings cannot reach the cam at alpha = 1.2 rad")
        return real(profile, design, points)

    monkeypatch.setattr(codesign_run, "simulate_cam", simulate_cam)
    r = codesign(small, lambda which: (ROBUST, CIRCLE), samples=200, article=False)
    assert r.nlp["success"] and r.fell_back and r.codesign.design == ROBUST
    assert r.nlp["judge_failed"] == "the strings cannot reach the cam at alpha = 1.2 rad"


def test_an_answer_that_fails_the_fine_check_is_solved_once_more_on_the_fine_grid(small, monkeypatch):
    nlp = codesign_run.codesign_nlp
    grids = []
    real = nlp.build

    def build(problem, warm, profile, samples=None, **kw):
        grids.append(samples)
        return real(problem, warm, profile, samples=samples, **kw)

    monkeypatch.setattr(nlp, "build", build)
    monkeypatch.setattr(nlp, "profile_holds", lambda problem, profile, design: False)
    r = codesign(small, lambda which: (ROBUST, CIRCLE), samples=200, article=False)
    assert grids == [None, nlp.FINE_SAMPLES] and r.nlp["success"]
    grids.clear()
    monkeypatch.setattr(nlp, "profile_holds", lambda problem, profile, design: True)
    codesign(small, lambda which: (ROBUST, CIRCLE), samples=200, article=False)
    assert grids == [None]  # the coarse answer holds: one solve


def test_the_nlp_holds_the_problems_bounds(small):
    """From the circle start the co-design takes r0 from 1.517 down to 1.32 mm; a lower bound at 1.45 holds it there."""
    b = small.bounds
    bounded = small.model_copy(update={"bounds": b.model_copy(update={"r0": b.r0.model_copy(update={"lower": 1.45})})})
    r = codesign(bounded, lambda which: (ROBUST, CIRCLE), samples=200, article=False)
    assert r.nlp["success"] and not r.fell_back
    assert r.codesign.design.r0 == pytest.approx(1.45, abs=1e-6)


def test_an_nlp_that_fails_says_which_rows_broke(small):
    """Five iterations (solver.max_iter 1) from the circle start: the NLP fails, the
    sequential route is kept, and the record names the worst rows with amounts
    (what a loaded band the NLP cannot hold reads as: 'loaded_stroke at <point> by ...')."""
    few = small.model_copy(update={"solver": small.solver.model_copy(update={"max_iter": 1})})
    r = codesign(few, lambda which: (ROBUST, CIRCLE), samples=200, article=False)
    assert not r.nlp["success"] and r.fell_back
    worst = r.nlp["what_broke"].split(", ")
    assert worst and all(" by " in w for w in worst), r.nlp["what_broke"]
