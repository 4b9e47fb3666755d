"""Deterministic multi-start IPOPT over (r0, r1, r3, d), judged by the exact model."""

import numpy as np

from ..model import Design, GeometryError, simulate
from ..model.symbolic import string_needed
from ..problem.schema import VARIABLES, Problem
from ..solvers import SolveResult, what_broke
from .constraints import evaluate
from .nlp import build
from .objectives import Judged
from .objectives import objective as get_objective

STRING_ALLOWANCE = 1.0  # mm beyond the shortest string that reaches


def baseline_design(problem: Problem) -> Design:
    return Design(**problem.design.model_dump())


def string_length(problem: Problem, r0, r1, r3, d) -> float:
    """The baseline's L, or the shortest that reaches plus an allowance, within bounds."""
    b = problem.bounds.L
    need = float(string_needed(r0, r1, r3, d)) + STRING_ALLOWANCE
    return float(np.clip(max(problem.design.L, need), b.lower, b.upper))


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
    r0, r1, r3, d = (float(x[n]) for n in VARIABLES)
    try:
        return Design(r0, r1, r3, d, string_length(problem, r0, r1, r3, d))
    except GeometryError:
        return None


def objective_value(problem: Problem, objective: str, design: Design, rows=None, kinematics=None) -> float:
    """The objective from the exact model (what is reported and compared)."""
    return get_objective(objective).exact(Judged(problem, design, objective, kinematics, rows))


def solve_from(problem: Problem, nlp, start: dict, verbose=False):
    nlp.start_from(start)
    sol = nlp.opti.run(verbose=verbose, max_iter=problem.solver.max_iter)
    x = {n: float(sol.value(nlp.x[n])) for n in VARIABLES}
    return sol, design_from(problem, x)


def nlp_string_length(problem: Problem) -> float:
    """L inside the NLP: it only shifts theta, so any fixed value serves."""
    b = problem.bounds.L
    return float(np.clip(problem.design.L, b.lower, b.upper))


def search(problem: Problem, objective: str | None = None, progress=iter, verbose=False) -> SolveResult:
    """Best exact-feasible optimum over the starts, or an honest failure."""
    objective = objective or problem.objective
    row = get_objective(objective, "search")
    best, tried, iters, elapsed, statuses, last_failed = None, 0, 0, 0.0, [], None
    nlp = build(problem, objective, nlp_string_length(problem))
    for start in progress(starts(problem)):
        sol, design = solve_from(problem, nlp, start, verbose)
        tried += 1
        iters += sol.iterations
        elapsed += sol.time_s
        statuses.append(sol.exit_status)
        if not sol.success or design is None:
            last_failed = sol
            continue
        try:
            k = simulate(design, 720)
        except GeometryError:  # an optimum outside the model's validity is no optimum
            continue
        rows = evaluate(problem, design, objective, k)
        if any(r["violated"] for r in rows):
            continue
        value = objective_value(problem, objective, design, rows, k)
        if row.better(value, best and best[0]):
            best = (value, design, rows, sol.exit_status)
    unit = row.unit
    if best is None:
        return diagnose(problem, objective, statuses, iters, elapsed, tried, verbose, last_failed)
    value, design, rows, status = best
    return SolveResult(
        success=True,
        exit_status=status,
        iterations=iters,
        time_s=elapsed,
        objective={"name": objective, "value": value, "unit": unit},
        design=design,
        constraints=rows,
        starts=tried,
        message=f"best of {tried} starts; {statuses.count(status)} converged",
    )


def diagnose(problem, objective, statuses, iters, elapsed, tried, verbose=False, last_failed=None) -> SolveResult:
    """No start gave a feasible optimum: find the least-violating design."""
    nlp = build(problem, objective, nlp_string_length(problem), elastic=True)
    sol, design = solve_from(problem, nlp, starts(problem)[0], verbose)
    rows = evaluate(problem, design, objective) if design is not None else []
    broken = [r for r in rows if r["violated"]]
    if broken:
        what = "; ".join(
            f"{r['name']} ({r['equation']}: {r['text']}) violated by {-r['margin']:.4g} {r['unit']}"
            for r in broken
        )
    else:
        what = "IPOPT found no optimum from any start (" + ", ".join(sorted(set(statuses))) + ")"
        what += what_broke(last_failed.violations if last_failed else ())
    return SolveResult(
        success=False,
        exit_status=statuses[0] if statuses else sol.exit_status,
        iterations=iters + sol.iterations,
        time_s=elapsed + sol.time_s,
        objective={"name": objective, "value": None, "unit": get_objective(objective).unit},
        design=design,
        constraints=rows,
        starts=tried,
        message=f"no feasible design: {what}",
    )

