"""The design stage end to end: search, then judge the optimum and the baseline."""

from dataclasses import dataclass, replace

import numpy as np

from .. import options
from ..model import Design, Kinematics, simulate
from ..problem.schema import Problem
from ..solvers import SolveResult
from .candidates import baseline_design
from .choices import ChoiceRow, Choices, choices_of, has_choices, misfit, ranked, variant
from .constraints import evaluate, judged_loaded, kinematic_twin
from .loaded import loaded_record, loaded_sensitivity, stroke_against_frequency
from .objectives import JudgedDesign
from .objectives import objective as get_objective
from .robust import Robustness, robustness
from .search import search
from .sensitivity import sensitivities
from .tolerance import Tolerance


@dataclass
class Assessment:
    """One design judged by the exact model."""

    design: Design
    kinematics: Kinematics
    constraints: list
    tolerance: Tolerance
    sensitivities: dict
    objective: float | None
    loaded: list | None = None  # stroke.judged: loaded: the judged loaded stroke at each point (design/loaded.py)
    loaded_sensitivity: dict | None = None  # and its sensitivity to k, I_w, C_D and s0 (the optimum's)

    def figures(self) -> dict:
        k = self.kinematics
        rows = {r["name"]: r for r in self.constraints}
        return {
            "design": self.design.as_dict(),
            "stroke_deg": float(np.degrees(k.stroke_left)),
            "stroke_in_constraints_deg": rows["stroke_min" if "stroke_min" in rows else "loaded_stroke"]["value"],
            "stuck_slack_peak_um": 1e3 * k.stuck_slack_peak,
            "tolerance_mm": self.tolerance.t_mm,
            "tolerance_binding": self.tolerance.binding,
            "objective": self.objective,
            "constraints": self.constraints,
            "sensitivities": self.sensitivities,
            **({"loaded": self.loaded} if self.loaded is not None else {}),
            **({"loaded_sensitivity": self.loaded_sensitivity} if self.loaded_sensitivity is not None else {}),
        }


def assess(problem: Problem, design: Design, objective: str, sensitivity: bool = False) -> Assessment:
    k = simulate(design)
    judged = JudgedDesign(problem, design, objective, k, evaluate(problem, design, objective, k))
    value = get_objective(objective).exact(judged)
    loaded = loaded_record(problem, design) if judged_loaded(problem) else None
    sens = loaded_sensitivity(problem, design) if loaded is not None and sensitivity else None
    return Assessment(design, k, judged.rows, judged.tolerance, sensitivities(design, k), value, loaded, sens)


@dataclass
class Outcome:
    problem: Problem
    result: SolveResult
    optimum: Assessment | None
    baseline: Assessment
    robust: Robustness | None = None  # None when there is no nominal optimum
    choices: Choices | None = None  # the ranked discrete choices (None: the bounds hold none)
    flight: dict | None = None  # stroke.judged: loaded: the loaded stroke against frequency (the report's page)


def design_search(problem: Problem) -> SolveResult:
    """The optimum of the problem's objective: the multi-start search of the
    objective (or of the one it is ``searched_as``), then its ``refine``."""
    row = get_objective(problem.objective, "optimize")
    result = search(problem, row.searched_as or row.name)
    if result.success and row.refine is not None:
        result = row.refine(problem, result)
    return result


_CHOICES: dict = {}  # problem (JSON) -> its ranked Choices: one enumeration per process


def choose(problem: Problem) -> Choices:
    """Every discrete choice of the bounds (lists, catalogues), each the design
    search over the rest, ranked; the best is rows[0]."""
    key = problem.model_dump_json()
    if key not in _CHOICES:
        rows = []
        for c in options.progress(choices_of(problem), f"{problem.name}: choices"):
            bad = misfit(problem, c)
            v = None if bad else variant(problem, c, problem.name)
            rows.append(ChoiceRow(c, v, None if bad else design_search(v), bad))
        _CHOICES[key] = ranked(problem.objective, rows)
    return _CHOICES[key]


def optimize(problem: Problem, result: SolveResult | None = None) -> Outcome:
    """The design stage: the design search (unless ``result`` is given), then
    the exact model's judgement of the optimum and of the baseline. Discrete
    choices in the bounds: each is searched, and the stage runs on the best
    (Outcome.problem is its problem, Outcome.choices the ranked table)."""
    table = None
    if result is None and has_choices(problem):
        table = choose(problem)
        best = table.best
        if best.problem is None:  # every choice ruled out: an infeasible problem, said as the search says it
            rule, amount, unit = best.misfit
            result = SolveResult(success=False, exit_status="Ruled_Out", iterations=0, time_s=0.0, starts=0, message=(
                f"no feasible design: every choice of the bounds is ruled out; {best.choice.label} by {rule} "
                f"by {amount:.4g} {unit}"))
        else:
            problem, result = best.problem, best.result
            if not result.success:
                result = replace(result, message=f"{result.message} (the least-violating choice, {best.choice.label})")
    objective = problem.objective
    result = result or design_search(problem)
    baseline = assess(problem, baseline_design(problem), objective)
    optimum = assess(problem, result.design, objective, sensitivity=True) if result.success else None
    robust = robustness(problem, result.design) if result.success else None
    flight = None
    if judged_loaded(problem) and result.success:
        kin = search(kinematic_twin(problem), objective)
        designs = {"Table 2 (baseline)": baseline.design, **({"kinematic optimum": kin.design} if kin.success else {}),
                   "loaded optimum": result.design}
        flight = stroke_against_frequency(problem, designs)
    return Outcome(problem, result, optimum, baseline, robust, choices=table, flight=flight)
