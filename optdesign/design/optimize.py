"""The design stage end to end: search, then judge the optimum and the baseline."""

from dataclasses import dataclass

import numpy as np

from ..model import Design, Kinematics, simulate
from ..problem.schema import Problem
from ..solvers import SolveResult
from .constraints import evaluate
from .robust import Robustness, robustness
from .search import baseline_design, objective_value, search
from .sensitivity import sensitivities
from .tolerance import Tolerance, centre_design, tolerance_at


@dataclass
class Assessment:
    """One design judged by the exact model."""

    design: Design
    kinematics: Kinematics
    constraints: list
    tolerance: Tolerance
    sensitivities: dict
    objective: float | None

    def figures(self) -> dict:
        k = self.kinematics
        rows = {r["name"]: r for r in self.constraints}
        return {
            "design": self.design.as_dict(),
            "stroke_deg": float(np.degrees(k.stroke_left)),
            "stroke_in_constraints_deg": rows["stroke_min"]["value"],
            "stuck_slack_peak_um": 1e3 * k.stuck_slack_peak,
            "tolerance_mm": self.tolerance.t_mm,
            "tolerance_binding": self.tolerance.binding,
            "objective": self.objective,
            "constraints": self.constraints,
            "sensitivities": self.sensitivities,
        }


def assess(problem: Problem, design: Design, objective: str) -> Assessment:
    k = simulate(design)
    rows = evaluate(problem, design, objective, k)
    tol = tolerance_at(problem, design, objective)
    if objective == "max_tolerance":
        value = tol.t_mm
    else:
        value = objective_value(problem, objective, design, rows, k)
    return Assessment(design, k, rows, tol, sensitivities(design, k), value)


@dataclass
class Outcome:
    problem: Problem
    result: SolveResult
    optimum: Assessment | None
    baseline: Assessment
    robust: Robustness | None = None  # None when there is no nominal optimum


def optimize(problem: Problem, progress=iter, verbose=False) -> Outcome:
    objective = problem.objective
    if objective == "max_tolerance":
        result = search(problem, "max_margin", progress, verbose)
        if result.success:
            design, tol, steps, converged = centre_design(problem, result.design)
            result.design = design
            result.constraints = evaluate(problem, design, objective)
            result.iterations += steps
            result.objective = {"name": objective, "value": tol.t_mm, "unit": "mm"}
            result.exit_status = "Solve_Succeeded" if converged else "Maximum_Iterations_Exceeded"
            result.message += f"; then {steps} Chebyshev-centre steps"
    else:
        result = search(problem, objective, progress, verbose)
    baseline = assess(problem, baseline_design(problem), objective)
    optimum = assess(problem, result.design, objective) if result.success else None
    robust = robustness(problem, result.design, verbose) if result.success else None
    return Outcome(problem, result, optimum, baseline, robust)
