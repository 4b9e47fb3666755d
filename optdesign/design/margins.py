"""The constraints' margins on CasADi symbols: one builder for the NLP, the
tolerance LP and the first-order propagation.

A margin is >= 0 when its constraint is met (design/constraints.py). The
stroke enters through ``constraints.stroke_deg`` (Eq. 14 under `fast`, else
the exact closure model), so the choice is made once. The design is a dict of
symbols (r0, r1, r3, d, L), so a caller may pass any expressions for them.
"""

from functools import lru_cache

import casadi as ca

from ..model import PARAMS
from ..model.symbolic import theta_function, unpack
from ..problem.schema import Problem
from .constraints import DEG, constraints_for, quantities


def judged(problem: Problem, objective: str | None = None) -> list:
    """The constraints a built part must meet (not the drawing's limits)."""
    return [c for c in constraints_for(problem, objective) if not c.nominal]


def turning_stroke(p, a_max, a_min):
    """Stroke [deg] from theta at the two turning-point crank angles of the left roller."""
    th = theta_function("left")
    return DEG * (th(a_max, p)[0] - th(a_min, p)[0])


def margins(problem: Problem, objective: str | None, dims: dict, exact, only_built: bool = False):
    """(constraint names, CasADi column of their margins) at ``dims`` (a dict
    r0, r1, r3, d, L of symbols or numbers); ``exact``: () -> the exact
    stroke [deg] (called only when the problem does not use Eq. 14);
    ``only_built``: the constraints a built part must meet only."""
    cons = judged(problem, objective) if only_built else constraints_for(problem, objective)
    q = quantities(problem, dims, exact)
    return tuple(c.name for c in cons), ca.vertcat(*[c.margin(q) for c in cons])


@lru_cache(maxsize=32)
def _turning_margins(problem_json: str, objective: str):
    problem = Problem.model_validate_json(problem_json)
    p = ca.SX.sym("p", len(PARAMS))
    a_max, a_min = ca.SX.sym("a_max"), ca.SX.sym("a_min")
    names, g = margins(problem, objective, unpack(p), lambda: turning_stroke(p, a_max, a_min), only_built=True)
    fn = ca.Function("margins", [p, a_max, a_min], [g, ca.jacobian(g, p)], ["p", "a_max", "a_min"], ["g", "J"])
    return fn, names


def margin_function(problem: Problem, objective: str | None = None):
    """(CasADi Function (p, a_max, a_min) -> (g, dg/dp), constraint names) of
    the built part's margins, p = [r0, r1, r3, d, L]; the stroke from theta
    at the turning-point crank angles a_max, a_min, so dg/dp at fixed angles
    is the total derivative there (envelope theorem)."""
    return _turning_margins(problem.model_dump_json(), objective or problem.objective)
