"""The judge's turns (periodic.judge_turns): one warm-up turn where the wing's
relaxation ends the start's transient well within it, up to JUDGE_TURNS where
it does not; with its fewer turns the judge still finds an orbit that is not the ODE's."""

import numpy as np
import pytest

from optdesign.loads import periodic, run
from optdesign.loads.periodic import collocation, judge, judge_turns, relaxation_turns


def test_the_turns_follow_the_relaxation(circle, model):
    arm = circle.lever_arm()
    fast = model.with_(frequency=5.0)
    assert periodic.JUDGE_DECAY * relaxation_turns(fast, arm) <= 1.0
    assert judge_turns(circle, fast, 3) == 2  # one warm-up turn, one judged
    slow = model.with_(loss_factor=model.loss_factor * periodic.JUDGE_DECAY * relaxation_turns(fast, arm) / 1.5)
    assert 1.0 < periodic.JUDGE_DECAY * relaxation_turns(slow.with_(frequency=5.0), arm) <= 2.0
    assert judge_turns(circle, slow.with_(frequency=5.0), 3) == 3
    assert judge_turns(circle, model.with_(loss_factor=1e-6), 3) == 3  # never beyond the most
    assert judge_turns(circle, model.with_(loss_factor=1e-6), 5) == 5
    assert judge_turns(circle, model.with_(drive="voltage"), 3) == 3  # its speed is an output: the most


def test_two_turns_judge_as_three_do_where_the_wing_relaxes(circle, model):
    """Where the transient is gone within the warm-up turn, the judged turn is the
    same orbit: the figures the files show agree to 1e-4 deg (a judge error is 3e-3 here, its limit 0.1) and 1e-5 relative."""
    m = model.with_(frequency=5.0)
    assert judge_turns(circle, m, 3) == 2
    p = collocation(circle, m, 360)
    two, three = judge(circle, m, p, 2), judge(circle, m, p, 3)
    assert two.turns == 2 and three.turns == 3
    assert np.degrees(np.max(np.abs(two.x[0] - three.x[0]))) < 1e-4  # solve_ivp at rtol 1e-8 over a turn more
    assert np.max(np.abs(two.x[1] - three.x[1])) < 1e-5 * np.max(np.abs(three.x[1]))
    assert abs(two.beta_error_deg - three.beta_error_deg) < 1e-4
    assert two.work == pytest.approx(three.work, rel=1e-6)
    assert two.dissipated == pytest.approx(three.dissipated, rel=1e-6)
    assert abs(two.work - two.dissipated - two.energy_change) < 1e-6 * abs(two.work)
    assert np.all(np.diff(two.time) > 0) and two.time[0] == pytest.approx(0.0, abs=1e-12)


def test_a_wrong_orbit_fails_the_fewer_turns(circle, model):
    """An NLP orbit moved off the ODE's (beta raised by 0.5 deg at every node but
    the start) is found by the two-turn judge, as by the stage (SolveFailed)."""
    m = model.with_(frequency=5.0)
    p = collocation(circle, m, 360)
    x = p.x.copy()
    x[0, 1:] += np.radians(0.5)
    wrong = periodic.PeriodicState(**{**p.__dict__, "x": x})
    j = judge(circle, m, wrong, judge_turns(circle, m, run.JUDGE_TURNS))
    assert j.turns == 2
    assert 0.45 < j.beta_error_deg < 0.55 and run.judge_failure(j)


def test_a_warm_up_at_warm_rtol_judges_as_one_at_the_judged_turns_rtol(circle, model, monkeypatch):
    """The warm-up turns only settle: integrated at WARM_RTOL (fewer right-hand sides than at
    1e-8), the judged turn and the judge's figures are those of a warm-up at 1e-8, to 1e-4 deg
    of beta (its limit 0.1) and 1e-6 of the turn's work; the turn still starts at time 0."""
    m = model.with_(frequency=5.0)
    p = collocation(circle, m, 360)
    calls = []
    real = periodic._ivp
    monkeypatch.setattr(periodic, "_ivp", lambda *a: calls.append(real(*a)) or calls[-1])
    loose = judge(circle, m, p, 2)
    warm_loose = calls[0].nfev
    monkeypatch.setattr(periodic, "WARM_RTOL", 1e-8)
    calls.clear()
    tight = judge(circle, m, p, 2)
    assert warm_loose < 0.8 * calls[0].nfev
    assert np.degrees(np.max(np.abs(loose.x[0] - tight.x[0]))) < 1e-4
    assert abs(loose.beta_error_deg - tight.beta_error_deg) < 1e-4
    assert loose.work == pytest.approx(tight.work, rel=1e-6)
    assert abs(loose.work - loose.dissipated - loose.energy_change) < 1e-6 * abs(loose.work)
    assert loose.time[0] == pytest.approx(0.0, abs=1e-12) and np.all(np.diff(loose.time) > 0)
