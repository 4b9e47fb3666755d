"""The co-design stage's routes and failures, with its slow steps (the design
search, the robust search, the cam transcription) replaced by stand-ins:
which design each step gets, and what a step's failure leaves (one message,
the other routes standing). The NLP and the Monte Carlo run for real (3 s)."""

from types import SimpleNamespace

import numpy as np
import pytest

from optdesign.codesign import codesign
from optdesign.codesign import run as codesign_run
from optdesign.errors import SolveFailed
from optdesign.geometry.support import FourierSupport
from optdesign.model import Design
from optdesign.problem.load import load_problem
from tests.conftest import PROBLEMS, TABLE2

ROBUST = Design(r0=1.5173189918877776, r1=1.0654526048258965, r3=2.216351076212769, d=11.41821746337095, L=34.7)
CIRCLE = FourierSupport(np.array([ROBUST.r1, 0.0]), np.array([0.0, 0.0]))


@pytest.fixture
def small():
    pr = load_problem(PROBLEMS / "ye2023.yaml", {})
    return pr.model_copy(update={"robust": pr.robust.model_copy(update={"nodes": 48})})


def test_by_default_the_article_route_is_table_2_with_its_own_cam(small, monkeypatch):
    asked = []

    def cam_for(problem, design):
        asked.append(design)
        return design, FourierSupport(np.array([design.r1, 0.0]), np.array([0.0, 0.0]))

    monkeypatch.setattr(codesign_run, "cam_for", cam_for)
    r = codesign(small, samples=200, sequential=(ROBUST, CIRCLE))
    assert asked == [Design(**TABLE2)]  # the problem's design: Table 2
    assert r.article.name == "article" and r.article.design == Design(**TABLE2) and r.article_failed is None


def test_an_article_cam_that_fails_leaves_the_other_routes(small, monkeypatch):
    def cam_for(problem, design):
        raise SolveFailed("ye2023: the cam transcription did not converge (IPOPT Maximum_Iterations_Exceeded)")

    monkeypatch.setattr(codesign_run, "cam_for", cam_for)
    r = codesign(small, samples=200, sequential=(ROBUST, CIRCLE))
    assert r.article is None and "did not converge" in r.article_failed
    assert r.codesign is not None and r.sequential.design == ROBUST


def test_cam_for_keeps_the_cams_best_assembly_and_names_a_failure(small, monkeypatch):
    calls = {}

    def synthesise(design, spec, max_iter):
        calls["max_iter"] = max_iter
        calls["nodes"] = spec
        return SimpleNamespace(success=calls.get("ok", True), exit_status="Infeasible_Problem_Detected", profile=CIRCLE)

    monkeypatch.setattr(codesign_run, "cam_spec", lambda problem, design, nodes: nodes)
    monkeypatch.setattr(codesign_run, "synthesise", synthesise)
    monkeypatch.setattr(codesign_run, "best_length", lambda profile, design, wrap: 36.0 + wrap)
    d, prof = codesign_run.cam_for(small, ROBUST)
    assert prof is CIRCLE and d == ROBUST.with_(L=36.0 + 2 * np.pi * small.cam.max_wrap_turns)
    assert calls == {"max_iter": 5 * small.solver.max_iter, "nodes": small.cam.nodes}
    calls["ok"] = False
    with pytest.raises(SolveFailed, match="ye2023: the cam transcription did not converge .IPOPT Infeasible_Problem_Detected"):
        codesign_run.cam_for(small, ROBUST)


def test_without_a_start_the_robust_geometry_is_searched_and_a_failure_is_one_line(small, monkeypatch):
    found = SimpleNamespace(success=True, design=TABLE2, message="", point=SimpleNamespace(design=ROBUST))
    monkeypatch.setattr(codesign_run, "design_search", lambda problem: SimpleNamespace(**{**vars(found), "design": Design(**TABLE2)}))
    seen = []
    monkeypatch.setattr(codesign_run, "robust_search", lambda problem, design: seen.append(design) or found)
    monkeypatch.setattr(codesign_run, "cam_for", lambda problem, design: (seen.append(design) or design, CIRCLE))
    r = codesign(small, samples=200, article=False)
    assert seen == [Design(**TABLE2), ROBUST]  # the optimum to the robust search, its answer to the cam
    assert r.sequential.design == ROBUST
    monkeypatch.setattr(codesign_run, "robust_search", lambda problem, design: SimpleNamespace(success=False, message="bracket empty"))
    with pytest.raises(SolveFailed, match="ye2023: no robust design: bracket empty"):
        codesign(small, samples=200, article=False)
    monkeypatch.setattr(codesign_run, "design_search", lambda problem: SimpleNamespace(success=False, message="infeasible"))
    with pytest.raises(SolveFailed, match="ye2023: no optimum: infeasible"):
        codesign(small, samples=200, article=False)
