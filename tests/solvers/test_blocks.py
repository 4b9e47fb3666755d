"""Derivatives by block (solvers.blocks) equal the whole graph's: the cam
NLP's and the co-design NLP's Jacobian and Lagrangian Hessian, same sparsity
and the same numbers, at a random point, for node pairs (stroke held) and
single nodes (a waveform)."""

import casadi as ca
import numpy as np
import pytest

from optdesign.cam.transcription import Transcription
from optdesign.codesign.nlp import build
from optdesign.design.candidates import baseline_design
from optdesign.geometry.support import FourierSupport


def whole_graph(opti):
    x, p, f, g = opti.x, opti.p, opti.f, opti.g
    sigma, lam = ca.MX.sym("s"), ca.MX.sym("l", g.numel())
    hess = ca.Function("h", [x, p, sigma, lam], [ca.triu(ca.hessian(sigma * f + ca.dot(lam, g), x)[0])])
    jac = ca.Function("j", [x, p], [g, ca.jacobian(g, x)])
    grad = ca.Function("f", [x, p], [f, ca.gradient(f, x)])
    return grad, jac, hess


def assert_blocked_is_whole(opti, x, p, rng):
    blocked = opti._expanded_derivatives()
    grad, jac, hess = whole_graph(opti)
    lam = rng.normal(size=opti.g.numel())
    for mine, ref in [(blocked["hess_lag"](x, p, 0.7, lam), hess(x, p, 0.7, lam)),
                      (blocked["jac_g"](x, p)[1], jac(x, p)[1]), (blocked["jac_g"](x, p)[0], jac(x, p)[0]),
                      (blocked["grad_f"](x, p)[1], grad(x, p)[1])]:
        assert mine.sparsity() == ref.sparsity()
        assert np.allclose(np.asarray(mine.nonzeros()), np.asarray(ref.nonzeros()), rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("bottom", [8, None])
def test_the_cam_nlps_block_derivatives_are_the_whole_graphs(bottom):
    opti = Transcription(16, 3, bottom).opti
    rng = np.random.default_rng(1)
    assert_blocked_is_whole(opti, rng.normal(size=opti.x.numel()), rng.uniform(0.5, 1.5, size=opti.p.numel()), rng)


def test_the_codesign_nlps_block_derivatives_are_the_whole_graphs(ye2023):
    design = baseline_design(ye2023)
    opti = build(ye2023, design, FourierSupport.circle(design.r1, order=3), nodes=16).opti
    rng = np.random.default_rng(2)
    start = np.asarray(opti.debug.value(opti.x, opti.initial()), float).ravel()
    assert_blocked_is_whole(opti, start * (1 + 1e-3 * rng.normal(size=start.size)), [], rng)


def test_the_loaded_design_nlps_interval_derivatives_are_the_whole_graphs():
    """stroke.judged: loaded: each operating point's collocation by interval
    (loads.design_term.by_intervals), the rest on its SX graph (Opti.rest_sx)."""
    from optdesign.design.candidates import nlp_string_length
    from optdesign.design.nlp import build as build_design
    from optdesign.pipeline.stages import with_settings
    from optdesign.problem import load_problem
    from tests.conftest import PROBLEMS

    flight = load_problem(PROBLEMS / "ye2023-flight.yaml")  # two of its five points: one at another stiffness
    problem = with_settings(flight, loads={"points": [{"frequency_hz": 9.5},
                                                      {"frequency_hz": 10.0, "stiffness": 68.4, "name": "0.8 k"}]})
    nlp = build_design(problem, problem.objective, nlp_string_length(problem))
    opti = nlp.opti
    assert len(opti.blocks) == 2 and opti.rest_sx
    nlp.start_from({"r0": 1.2, "r1": 1.0, "r3": 2.5, "d": 11.0})
    rng = np.random.default_rng(3)
    start = np.asarray(opti.debug.value(opti.x, opti.initial()), float).ravel()
    assert_blocked_is_whole(opti, start * (1 + 1e-3 * rng.normal(size=start.size)), [], rng)
