"""Candidate designs of the search: the baseline, the starts, and a design
from the NLP's unknowns (with its string length)."""

import numpy as np

from .. import precision
from ..model import Design, GeometryError
from ..model.symbolic import string_needed
from ..problem import design_of
from ..problem.schema import VARIABLES, Problem

STRING_ALLOWANCE = 1.0  # mm beyond the shortest string that reaches


def baseline_design(problem: Problem) -> Design:
    return design_of(problem)


def string_length(problem: Problem, r0, r1, r3, d) -> float:
    """The baseline's L, or the shortest that reaches plus an allowance, within bounds."""
    b = problem.bounds.L
    need = float(string_needed(r0, r1, r3, d)) + STRING_ALLOWANCE
    return float(np.clip(max(problem.design.L, need), b.lower, b.upper))


def nlp_string_length(problem: Problem) -> float:
    """L inside the NLP: it only shifts theta, so any fixed value serves."""
    b = problem.bounds.L
    return float(np.clip(problem.design.L, b.lower, b.upper))


def starts(problem: Problem) -> list[dict]:
    """The baseline (clipped into bounds), then seeded random designs that close."""
    b = problem.bounds
    lo = np.array([getattr(b, n).lower for n in VARIABLES])
    hi = np.array([getattr(b, n).upper for n in VARIABLES])
    base = np.clip([getattr(problem.design, n) for n in VARIABLES], lo, hi)
    out = [dict(zip(VARIABLES, map(float, base)))]
    rng = np.random.default_rng(problem.solver.seed)
    m = problem.collision_margin
    for _ in range(1000 * problem.solver.starts):
        if len(out) >= problem.solver.starts:
            break
        x = dict(zip(VARIABLES, map(float, rng.uniform(lo, hi))))
        if x["r0"] + x["r3"] + x["r1"] < m * x["d"]:
            out.append(x)
    return out


def design_from(problem: Problem, x: dict) -> Design | None:
    """The design of the unknowns ``x`` (r0, r1, r3, d) with its string length; None where no loop closes."""
    r0, r1, r3, d = (precision.solved(x[n]) for n in VARIABLES)  # not the solver's last digits
    try:
        return Design(r0, r1, r3, d, precision.solved(string_length(problem, r0, r1, r3, d)))
    except GeometryError:
        return None
