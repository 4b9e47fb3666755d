"""The co-design stage end to end in a few seconds: ye2023's robust geometry
with a circle as its sequential cam (order 1, 48 nodes, 200 builds), judged
by a fresh cam Monte Carlo (other builds) and the forward simulator."""

import numpy as np
import pytest

from optdesign.codesign import codesign
from optdesign.codesign import run as codesign_run
from optdesign.design.yield_ import cam_monte_carlo
from tests.codesign.conftest import CIRCLE, ROBUST

Z95 = 1.644854  # normal table




def test_the_codesign_from_a_circle_start_against_its_judges(small):
    """One run (4 s), three checks: in one test, since mutmut's coverage sees a module
    fixture's calls in its first reader only."""
    result = codesign(small, lambda which: (ROBUST, CIRCLE), samples=200)
    beats_its_start_in_a_fresh_monte_carlo(small, result)
    nlps_figures_are_the_judges(small, result)
    record_carries_the_judges_figures(small, result)


def beats_its_start_in_a_fresh_monte_carlo(small, result):
    assert not result.fell_back and result.nlp["success"]
    assert result.sequential.design == ROBUST and result.codesign.design != ROBUST
    fresh = {r.name: cam_monte_carlo(small, r.profile, r.design, 400, seed=99) for r in (result.codesign, result.sequential)}
    p95 = {n: np.percentile(m.builds.peak_um, 95) for n, m in fresh.items()}
    assert fresh["codesign"].value >= fresh["sequential"].value - 2 * np.sqrt(0.25 / 400)
    assert p95["codesign"] < 0.5 * p95["sequential"]  # measured: 75 against 232 um


def nlps_figures_are_the_judges(small, result):
    """The NLP's nominal peak and stroke against the forward simulator's, and
    its first-order p95 (nominal + swing/2 + ((1.645 sigma)^2 + (0.45 swing)^2)^0.5,
    swing = the arm 2 r1 times P = 1 deg) against the Monte Carlo's."""
    info, cd = result.nlp, result.codesign
    assert (info["nodes"], info["harmonics"], info["objective"]) == (48, 1, "p95")
    assert info["nominal_peak_nlp_um"] == pytest.approx(cd.nominal_um, rel=0.03)
    assert info["stroke_deg_nlp"] == pytest.approx(cd.stroke_deg, abs=0.1)
    swing = 1e3 * 2 * cd.design.r1 * np.radians(small.tolerances.assembly.precision_deg)
    p95 = info["nominal_peak_nlp_um"] + swing / 2 + np.hypot(Z95 * info["sigma_peak_um"], 0.45 * swing)
    assert p95 == pytest.approx(cd.p95(), rel=0.05)  # measured: 74.9 against 74.7 um
    # at P = 0 (the same builds, no phase error) the Monte Carlo's p95 is nominal + 1.645 sigma: measured
    # sigma 10.2 against the NLP's 9.9 um (with sigma_peak doubled the NLP said 12.1 where its builds gave 9.0)
    at0 = cd.record()["precision_sweep"][0]
    assert at0["precision_deg"] == 0.0
    assert info["sigma_peak_um"] == pytest.approx((at0["p95_um"] - cd.nominal_um) / Z95, rel=0.15)


def record_carries_the_judges_figures(small, result):
    cd = result.codesign
    rec = cd.record()
    assert rec["design"] == cd.design.as_dict() and rec["stroke_deg"] == cd.stroke_deg
    assert rec["support_function"]["a"] == list(cd.profile.a) and len(rec["support_function"]["b"]) == 2
    assert rec["yield"]["yield"] == cd.mc.value and rec["yield"]["samples"] == 200
    assert rec["stuck_slack_um"]["p95"] == cd.p95() and rec["stuck_slack_um"]["nominal"] == cd.nominal_um
    assert [p["precision_deg"] for p in rec["precision_sweep"]] == [0.0, 0.25, 0.5, 1.0, 2.0]
    sweep = [p["p95_um"] for p in rec["precision_sweep"]]
    assert sweep == sorted(sweep) and sweep[3] == pytest.approx(cd.p95())  # P = 1 deg: ye2023's own
    assert 0 < rec["max_wrap_turns"] <= small.cam.max_wrap_turns + 1e-6
    assert 0 <= rec["min_wrap_turns"] <= rec["max_wrap_turns"]  # turns, each strand's least and largest wrap
    assert result.sequential.name == "sequential" and result.article.name == "article" and cd.name == "codesign"
    assert rec["least_axis_distance_mm"] >= rec["axle_min_mm"] - 1e-9
    assert result.sequential.record()["least_axis_distance_mm"] == pytest.approx(ROBUST.r1)  # a circle: its radius
    assert result.article is not None and result.article_failed is None
    assert result.article.design == ROBUST and result.article.p95() == pytest.approx(result.sequential.p95())
    t = result.timings
    assert t["total_s"] == pytest.approx(sum(t[k] for k in ("robust_cam_s", "sequential_s", "nlp_s", "judge_s", "article_s")))
    assert all(v >= 0 for v in t.values())


def test_a_codesign_that_loses_reports_the_sequential_route(small, monkeypatch):
    monkeypatch.setattr(codesign_run, "better", lambda a, b: False)
    r = codesign(small, lambda which: (ROBUST, CIRCLE), samples=200, article=False)
    assert r.fell_back and r.article is None and r.nlp["success"]
    assert r.codesign.name == "codesign" and r.codesign.design == ROBUST and r.codesign.mc is r.sequential.mc
    assert r.codesign.p95() == r.sequential.p95()


def test_an_nlp_stopped_by_its_iteration_limit_keeps_the_sequential_route(small):
    """solver.max_iter 2: the co-design NLP gets 5 x 2 = 10 iterations (it needs about 40 here)."""
    stopped = small.model_copy(update={"solver": small.solver.model_copy(update={"max_iter": 2})})
    r = codesign(stopped, lambda which: (ROBUST, CIRCLE), samples=200, article=False)
    assert not r.nlp["success"] and r.nlp["iterations"] <= 10
    assert r.fell_back and r.codesign.design == ROBUST and "sigma_peak_um" not in r.nlp
