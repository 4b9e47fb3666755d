"""Where the loads judge disagrees, the stage solves again at more nodes
(docs/methods.md (Loads)): the O(h^4) transcription's error, not the limits, moves."""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from optdesign.errors import SolveFailed
from optdesign.loads import run
from optdesign.loads.params import load_model
from optdesign.loads.rollers import CircleRoller
from optdesign.problem import design_of, load_problem

YE = Path(__file__).resolve().parents[2] / "problems" / "ye2023.yaml"


@pytest.fixture(scope="module")
def ye2023():
    return load_problem(YE)


def test_resample_is_exact_for_band_limited_rows():
    a, b = (np.linspace(0, 2 * np.pi, n, endpoint=False) for n in (36, 144))
    rows = lambda t: np.vstack([np.sin(t) + 0.3 * np.cos(7 * t), 2 + np.cos(3 * t)])  # noqa: E731
    assert np.max(np.abs(run.resample(rows(a), 144) - rows(b))) < 1e-12
    assert np.max(np.abs(run.resample(rows(b), 36) - rows(a))) < 1e-12


def fake_stage(monkeypatch, beta_error_at):
    """robust_collocation and judge replaced: the judge's beta error is a function of the node count."""
    calls = []

    def collocation(roller, m, nodes, x0=None):
        calls.append((nodes, None if x0 is None else x0.shape[1]))
        return SimpleNamespace(success=nodes in beta_error_at, exit_status="x", alpha=np.zeros(nodes),
                               x=np.zeros((2, nodes)))

    monkeypatch.setattr(run, "robust_collocation", collocation)
    monkeypatch.setattr(run, "judge", lambda roller, m, p, turns: SimpleNamespace(
        beta_error_deg=beta_error_at[p.alpha.size], tension_error=0.0, alpha=p.alpha, x=p.x,
        series=lambda name: np.full(p.alpha.size, 1 / (2 * np.pi * 10.0))))  # dt/dalpha at 10 Hz
    monkeypatch.setattr(run, "check_stall", lambda *a, **k: None)
    monkeypatch.setattr(run, "attracted_start", lambda *a: None)
    monkeypatch.setattr(run, "judge_turns", lambda roller, m, most: most)  # no model here to relax on
    return calls


def test_a_disagreeing_judge_doubles_the_nodes_until_it_agrees(monkeypatch, ye2023):
    calls = fake_stage(monkeypatch, {40: 0.5, 80: 0.2, 160: 0.01, 320: 0.001})
    r = run.solve_loads(ye2023, None, None, nodes=40)
    assert r.judged_ok and r.periodic.alpha.size == 160
    assert calls == [(40, None), (80, 80), (160, 160)]  # each warm-started from the last, resampled


def test_beyond_the_refinements_the_judge_is_enforced_or_reported(monkeypatch, ye2023):
    fake_stage(monkeypatch, {40: 0.5, 80: 0.3, 160: 0.2, 320: 0.001})
    with pytest.raises(SolveFailed, match=r"0.2 deg of beta \(limit 0.1 deg\) at 160 nodes"):
        run.solve_loads(ye2023, None, None, nodes=40)
    r = run.solve_loads(ye2023, None, None, nodes=40, enforce=False)
    assert not r.judged_ok and r.judged.beta_error_deg == 0.2


def test_a_refined_nlp_that_fails_keeps_the_judged_coarse_answer(monkeypatch, ye2023):
    fake_stage(monkeypatch, {40: 0.5})  # 80 nodes: IPOPT fails
    with pytest.raises(SolveFailed, match=r"0.5 deg of beta .* at 40 nodes"):
        run.solve_loads(ye2023, None, None, nodes=40)


@pytest.mark.slow
def test_near_the_mode_the_refined_collocation_passes_the_judge(ye2023):
    """ye2023 Table 2 at 19 Hz (the mode's second sub-harmonic): 0.138 deg at 360 nodes, within 0.1 deg at 720."""
    m = load_model(ye2023, "frequency", 19.0)
    r = run.solve_loads(ye2023, CircleRoller(design_of(ye2023)), m, nodes=360)
    assert r.periodic.alpha.size == 720
    assert r.judged.beta_error_deg < run.JUDGE_BETA_DEG and r.judged.tension_error < run.JUDGE_TENSION


def test_only_a_strongly_damped_orbit_starts_from_the_ode(ye2023):
    """The wing relaxes on its string within 0.05 % of a turn at 0.5 Hz, 20 % at 10 Hz."""
    assert run.relaxation_turns(load_model(ye2023, "frequency", 0.5)) < run.ATTRACTING
    assert run.attracted_start(CircleRoller(design_of(ye2023)), load_model(ye2023, "frequency", 10.0), 360) is None
    assert run.attracted_start(CircleRoller(design_of(ye2023)), load_model(ye2023, "voltage"), 360) is None


@pytest.mark.slow
def test_at_half_a_hertz_the_ode_start_converges_in_a_few_iterations(ye2023):
    """From the kinematic start IPOPT stopped at 200 iterations (then the fallback ran): 7 s of 14 s."""
    from optdesign.loads.periodic import collocation

    roller, m = CircleRoller(design_of(ye2023)), load_model(ye2023, "frequency", 0.5)
    p = collocation(roller, m, 360, x0=run.attracted_start(roller, m, 360))
    assert p.success and p.iterations <= 10
