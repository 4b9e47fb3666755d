"""What the design objectives do: one behaviour row beside each row of the
catalog (optdesign/objectives_catalog.py: names, units, sense, descriptions,
flags), which the schema and the README read without importing this.

Read by the NLP (``term``), the search (``sense``, ``exact``), the optimize
stage (``searched_as``, ``refine``) and the reports (``unit``).

Adding an objective: its metadata row in the catalog, and its behaviour in
``_BEHAVIOUR`` below. Its ``term`` gets a ``Terms`` (the NLP's variables,
stroke, sizing margins and helpers, see design/nlp.py) and returns (value in
``unit``, the quantity IPOPT minimises, of order one); a loads objective
builds its term from a loads model on ``terms.p``. Its ``exact`` gets a
``JudgedDesign`` (the judged design: problem, design, simulated kinematics,
constraint rows, tolerance, each computed on first use) and returns the value
the exact model gives, which is what is reported and compared. ``stages``
says which stages accept it as the problem's objective (``search``: the
multi-start NLP optimises it directly; ``optimize`` and ``cam``: reached
through the optimize stage's design search).
"""

from collections.abc import Callable
from dataclasses import dataclass, fields
from functools import cached_property

import numpy as np

from .. import objectives_catalog as catalog
from ..loads.design_term import peak_tension_term
from ..loads.params import load_model
from ..loads.rollers import CircleRoller
from ..loads.run import solve_loads
from ..model import JUDGE_POINTS, Design, Kinematics, simulate
from ..model.symbolic import pair_sum_function
from ..problem.schema import Problem
from ..solvers import SolveResult
from .constraints import evaluate
from .tolerance import Tolerance, centre_design, tolerance_at


@dataclass
class JudgedDesign:
    """A design as the exact model judges it; each figure made on first use."""

    problem: Problem
    design: Design
    objective: str
    given_kinematics: Kinematics | None = None
    given_rows: list | None = None

    @cached_property
    def kinematics(self) -> Kinematics:
        return self.given_kinematics or simulate(self.design, JUDGE_POINTS)

    @cached_property
    def rows(self) -> list:
        return self.given_rows or evaluate(self.problem, self.design, self.objective, self.kinematics)

    @cached_property
    def tolerance(self) -> Tolerance:
        return tolerance_at(self.problem, self.design, self.objective)


@dataclass(frozen=True, kw_only=True)
class Objective(catalog.ObjectiveInfo):
    """A catalog row with its behaviour."""

    exact: Callable  # JudgedDesign -> float, in unit
    term: Callable | None = None  # Terms -> (value, minimised); None: reached via searched_as + refine
    refine: Callable | None = None  # (problem, SolveResult) -> SolveResult, from the searched_as search


# --- NLP terms ---------------------------------------------------------------


def _min_mismatch_term(t):
    nodes = t.problem.solver.nodes
    alpha = np.linspace(0.0, np.pi, nodes, endpoint=False).reshape(1, -1)
    S_of = pair_sum_function().map(nodes)
    S = S_of(alpha, t.p)[0]
    S0 = lambda s: np.asarray(S_of(alpha, t.p_at(s))[0]).ravel()  # noqa: E731
    s_hi = t.variable(lambda s: S0(s).max(), 10.0)
    s_lo = t.variable(lambda s: S0(s).min(), 10.0)
    t.constrain("stuck_slack_epigraph_hi", s_hi - S, lower=0.0, scale=0.01)
    t.constrain("stuck_slack_epigraph_lo", S - s_lo, lower=0.0, scale=0.01)
    value = 1e3 * t.x["r1"] * (s_hi - s_lo)
    return value, value / 100.0


def _max_margin_term(t):
    m = t.variable(lambda s: 0.0, 0.1)
    for i, g in enumerate(t.sizing):
        t.constrain(f"margin_epigraph_{i}", g - m, lower=0.0, scale=0.1)
    return m, -m / 0.1


def _min_width_term(t):
    value = 2 * (t.x["r0"] + t.x["r3"])
    return value, value


def _max_stroke_term(t):
    return t.stroke_deg, -t.stroke_deg / 180.0


# --- exact values ------------------------------------------------------------


def _peak_um(j: JudgedDesign) -> float:
    return 1e3 * j.kinematics.stuck_slack_peak


def _least_margin(j: JudgedDesign) -> float:
    return min(r["normalised_margin"] for r in j.rows if r["kind"] == "sizing")


def _stroke_deg(j: JudgedDesign) -> float:
    return float(np.degrees(j.kinematics.stroke_left))


def _peak_tension(j: JudgedDesign) -> float:
    """The loads stage's judged peak tension (solve_ivp from the periodic state)."""
    r = solve_loads(j.problem, CircleRoller(j.design), load_model(j.problem, "frequency"))
    return r.summary()["tension_peak_N"]


def _centre(problem: Problem, result: SolveResult) -> SolveResult:
    """From the max_margin optimum to the centre of the linearised feasible region."""
    design, tol, steps, converged = centre_design(problem, result.design)
    result.design = design
    result.constraints = evaluate(problem, design, "max_tolerance")
    result.iterations += steps
    result.objective = {"name": "max_tolerance", "value": tol.t_mm, "unit": "mm"}
    result.exit_status = "Solve_Succeeded" if converged else "Maximum_Iterations_Exceeded"
    result.message += f"; then {steps} Chebyshev-centre steps"
    return result


_BEHAVIOUR = {
    "min_mismatch": {"exact": _peak_um, "term": _min_mismatch_term},
    "max_margin": {"exact": _least_margin, "term": _max_margin_term},
    "min_width": {"exact": lambda j: 2 * (j.design.r0 + j.design.r3), "term": _min_width_term},
    "max_stroke": {"exact": _stroke_deg, "term": _max_stroke_term},
    "min_peak_tension": {"exact": _peak_tension, "term": peak_tension_term},
    "max_tolerance": {"exact": lambda j: j.tolerance.t_mm, "refine": _centre},
}
OBJECTIVES = {
    i.name: Objective(**{f.name: getattr(i, f.name) for f in fields(i)}, **_BEHAVIOUR[i.name])
    for i in catalog.CATALOG
}
NAMES = catalog.NAMES


def objective(name: str, stage: str | None = None) -> Objective:
    """The row of ``name``; a UserError when ``stage`` does not support it."""
    catalog.info(name, stage)
    return OBJECTIVES[name]


def objective_value(problem: Problem, objective: str, design: Design, rows=None, kinematics=None) -> float:
    """The objective from the exact model (what is reported and compared)."""
    return OBJECTIVES[objective].exact(JudgedDesign(problem, design, objective, kinematics, rows))
