"""First-order propagation of the tolerances through exact CasADi derivatives.

For each constraint margin g(p), p = (r0, r1, r3, d, L), and independent
errors of standard deviation s_i: sigma_g = sqrt(sum_i (dg/dp_i s_i)^2),
plus the line's diameter error (string.tolerance, one spool): it moves r1
and r3 by half of it together, a term (0.5 (dg/dr1 + dg/dr3) s_line)^2.
The stroke enters through the crank angles of its turning points, where
dtheta/dalpha = 0, so its derivative is dtheta/dp at fixed alpha (envelope
theorem): the margins are written as functions of (p, a_max, a_min) and
differentiated in p alone. The same Function serves the robust NLP (on its
own turning-point unknowns) and the numbers at a simulated design.
"""

from functools import lru_cache

import casadi as ca
import numpy as np

from ..model import JUDGE_POINTS, PARAMS, Design, simulate
from ..model.symbolic import peak_gradient_function
from ..problem.schema import Problem, Tolerances
from .margins import judged, margin_function, turning_stroke

EPS = 1e-12  # inside the square root: sigma stays differentiable where every dg/dp is 0


def sigmas(tol: Tolerances) -> np.ndarray:
    """Standard deviation of each dimension's error [mm], in PARAMS order:
    t / sqrt(3) for uniform on +-t, t / 3 for normal."""
    t = np.array([getattr(tol, n) for n in PARAMS], dtype=float)
    return t / np.sqrt(3.0) if tol.distribution == "uniform" else t / 3.0


def line_sigma(problem: Problem) -> float:
    """Standard deviation of the line's diameter error (string.tolerance) [mm],
    as sigmas'; one spool, so it moves r1 and r3 (their pitch radii) by half of it together."""
    t = problem.string.tolerance
    return t / np.sqrt(3.0) if problem.tolerances.distribution == "uniform" else t / 3.0


def line_gradient(J):
    """dg/d(line diameter) of every row of J (wrt PARAMS): half of dg/dr1 + dg/dr3."""
    return 0.5 * (J[:, R1] + J[:, R3])


R1, R3 = PARAMS.index("r1"), PARAMS.index("r3")


def sigma_of(J, s, s_line: float = 0.0):
    """sigma_g of every row of J (numbers or CasADi), for std devs s of the
    parts and s_line of the line's diameter (line_sigma)."""
    if isinstance(J, (ca.SX, ca.MX)):
        Js = J @ ca.diag(ca.DM(s))
        if s_line > 0:
            Js = ca.horzcat(Js, line_gradient(J) * s_line)
        return ca.sqrt(ca.sum2(Js * Js) + EPS)
    J = np.asarray(J)
    Js = J * np.asarray(s)[None, :]
    if s_line > 0:
        Js = np.hstack([Js, line_gradient(J)[:, None] * s_line])
    return np.sqrt(np.sum(Js * Js, axis=1))


def first_order(problem: Problem, design: Design, kinematics=None, objective=None) -> dict:
    """sigma of every judged margin, and the variance shares of the stroke and
    the peak stuck/slack by dimension, at ``design``."""
    k = kinematics or simulate(design, JUDGE_POINTS)
    fn, names = margin_function(problem, objective)
    p = design.as_vector()
    _, J = fn(p, k.left.alpha_max, k.left.alpha_min)
    J = np.asarray(J)
    s, s_line = sigmas(problem.tolerances), line_sigma(problem)
    stroke_grad = _stroke_gradient(p, k.left.alpha_max, k.left.alpha_min)
    a_hi, a_lo = k.pair_sum_extremes
    peak_grad = 1e3 * np.asarray(peak_gradient_function()(p, a_hi, a_lo)).ravel()
    return {
        "sigma": dict(zip(names, map(float, sigma_of(J, s, s_line)))),
        "constraints": {n: _shares(J[i], s, c.unit, s_line)
                        for i, (n, c) in enumerate(zip(names, judged(problem, objective)))},
        "stroke": _shares(stroke_grad, s, "deg", s_line),
        "stuck_slack_peak": _shares(peak_grad, s, "um", s_line),
    }


@lru_cache(maxsize=1)
def _stroke_jacobian():
    p = ca.SX.sym("p", len(PARAMS))
    a_max, a_min = ca.SX.sym("a_max"), ca.SX.sym("a_min")
    stroke = turning_stroke(p, a_max, a_min)
    return ca.Function("dstroke", [p, a_max, a_min], [ca.gradient(stroke, p)])


def _stroke_gradient(p, a_max, a_min) -> np.ndarray:
    """d(stroke)/dp [deg/mm] at the turning points (envelope theorem)."""
    return np.asarray(_stroke_jacobian()(p, a_max, a_min)).ravel()


def _shares(grad, s, unit, s_line: float = 0.0) -> dict:
    """sigma of a figure and each dimension's share of its variance (with a
    line tolerance, the line's diameter as "string" too)."""
    grad = np.asarray(grad, dtype=float)
    names, terms, grads = list(PARAMS), list((grad * s) ** 2), list(grad)
    if s_line > 0:
        g_line = 0.5 * (grad[R1] + grad[R3])
        names, terms, grads = names + ["string"], terms + [(g_line * s_line) ** 2], grads + [g_line]
    total = float(np.sum(np.asarray(terms)))
    return {
        "sigma": float(np.sqrt(total)),
        "unit": unit,
        "gradient_per_mm": dict(zip(names, map(float, grads))),
        "share": dict(zip(names, (float(t / total) if total > 0 else 0.0 for t in terms))),
    }
