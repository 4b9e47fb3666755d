"""Manufacturing tolerance: the largest t such that every dimension may err by
+-t at once and no (linearised) constraint breaks. A Chebyshev-centre LP in
the infinity norm, solved by cvxpy with Clarabel."""

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ..errors import NumericalError
from ..model import Design
from ..model.symbolic import stroke_function
from ..problem.schema import VARIABLES, Problem
from .candidates import design_from
from .constraints import DEG, evaluate
from .margins import margins


def chebyshev_box(A, b, center=None, lower=None, upper=None, trust=None):
    """max t s.t. A (c + e) <= b for every |e|_inf <= t.

    Worst case of a_i . e over the box is t |a_i|_1, so the rows read
    A c + t |A| 1 <= b. ``center`` fixed: the tolerance at that point; free:
    the Chebyshev centre (within ``lower``/``upper``, and within ``trust``
    of ``center`` when both are given). Returns (t, c, binding row indices).
    """
    import cvxpy as cp  # heavy (1-2 s): imported where used, so the CLI starts fast
    A = np.atleast_2d(np.asarray(A, dtype=float))
    b = np.asarray(b, dtype=float)
    n = A.shape[1]
    t = cp.Variable(nonneg=True)
    free = center is None or trust is not None
    c = cp.Variable(n) if free else cp.Constant(np.asarray(center, dtype=float))
    rows = A @ c + t * np.abs(A).sum(axis=1) <= b
    cons = [rows]
    if free and lower is not None:
        cons.append(c >= lower)
    if free and upper is not None:
        cons.append(c <= upper)
    if trust is not None and center is not None:
        cons.append(cp.norm_inf(c - center) <= trust)
    prob = cp.Problem(cp.Maximize(t), cons)
    prob.solve(solver=cp.CLARABEL)
    if prob.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
        return 0.0, np.asarray(center if center is not None else np.full(n, np.nan)), []
    cval = np.asarray(c.value, dtype=float).ravel()
    tval = float(t.value)
    slack = b - A @ cval - tval * np.abs(A).sum(axis=1)
    binding = [int(i) for i in np.flatnonzero(slack <= 1e-7 * max(1.0, np.abs(b).max()))]
    return tval, cval, binding


@lru_cache(maxsize=32)
def _margin_function(problem_json: str, objective: str):
    """CasADi x -> margins (>= 0 when met) of every constraint, and dg/dx; the
    exact stroke by the rootfinder of its turning points."""
    problem = Problem.model_validate_json(problem_json)
    x = ca.MX.sym("x", len(VARIABLES))
    dims = {**{n: x[i] for i, n in enumerate(VARIABLES)}, "L": problem.design.L}
    names, g = margins(problem, objective, dims,
                       lambda: DEG * stroke_function("left")(ca.vertcat(x, problem.design.L))[0])
    return ca.Function("margins", [x], [g, ca.jacobian(g, x)]), list(names)


@dataclass(frozen=True)
class Tolerance:
    t_mm: float
    binding: list  # names of the constraints that limit t
    center: dict  # the box centre (the design itself unless moved)


def linearised(problem: Problem, design: Design, objective=None):
    fn, names = _margin_function(problem.model_dump_json(), objective or problem.objective)
    x0 = np.array([getattr(design, n) for n in VARIABLES])
    g, J = (np.asarray(v, dtype=float) for v in fn(x0))
    bad = [n for n, gi, Ji in zip(names, g.ravel(), J) if not np.isfinite(gi) or not np.all(np.isfinite(Ji))]
    if bad:
        raise NumericalError(f"tolerance LP: constraint {', '.join(bad)} or its gradient is not finite at {design}")
    # margin(x) ~ g + J (c - x0) >= 0   <=>   -J c <= g - J x0
    return x0, -J, g.ravel() - J @ x0, names


def tolerance_at(problem: Problem, design: Design, objective=None) -> Tolerance:
    x0, A, b, names = linearised(problem, design, objective)
    t, c, binding = chebyshev_box(A, b, center=x0)
    return Tolerance(t, [names[i] for i in binding], dict(zip(VARIABLES, map(float, c))))


def centre_design(problem: Problem, start: Design, iters: int = 100, trust: float = 0.5):
    """Move to the centre of the linearised feasible polytope, re-linearising
    each step (sequential LP with a trust region), until the exact model's
    tolerance stops growing (by less than 1e-6 of itself a step). Returns
    (design, Tolerance, steps, converged)."""
    b = problem.bounds
    lo = np.array([getattr(b, n).lower for n in VARIABLES])
    hi = np.array([getattr(b, n).upper for n in VARIABLES])
    design, tol = start, tolerance_at(problem, start)
    for step in range(1, iters + 1):
        x0, A, rhs, _ = linearised(problem, design)
        _, c, _ = chebyshev_box(A, rhs, center=x0, lower=lo, upper=hi, trust=trust)
        moved = float(np.max(np.abs(c - x0)))
        candidate = design_from(problem, dict(zip(VARIABLES, c)))
        ok = candidate is not None and not any(r["violated"] for r in evaluate(problem, candidate))
        new = tolerance_at(problem, candidate) if ok else None
        if new is not None and new.t_mm >= tol.t_mm:
            gain = new.t_mm - tol.t_mm
            design, tol = candidate, new
            if moved < 1e-9 or gain <= 1e-6 * new.t_mm:  # t is flat along what is left
                return design, tol, step, True
        else:
            trust *= 0.5
            if trust < 1e-9:
                return design, tol, step, True
    return design, tol, iters, False
