"""The design objectives as data, like the constraints: one row each.

Read by the NLP (``term``), the search (``sense``, ``exact``), the optimize
stage (``searched_as``, ``refine``), the schema's `objective` field and the
README (``name``, ``description``, ``unit``) and the reports (``unit``).

Adding an objective is ONE change: a new ``Objective(...)`` in ``_ROWS``
below. Its ``term`` gets a ``Terms`` (the NLP's variables, stroke, sizing
margins and helpers, see design/nlp.py) and returns (value in ``unit``,
the quantity IPOPT minimises, of order one); a loads objective builds its
term from a loads model on ``terms.p``. Its ``exact`` gets a ``Judged`` (the
judged design: problem, design, simulated kinematics, constraint rows,
tolerance, each computed on first use) and returns the value the exact model
gives, which is what is reported and compared. ``stages`` says which stages
accept it as the problem's objective (``search``: the multi-start NLP
optimises it directly; ``optimize`` and ``cam``: reached through the optimize
stage's design search).
"""

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..errors import UserError


@dataclass
class Judged:
    """A design as the exact model judges it; each figure made on first use."""

    problem: object
    design: object
    objective: str
    given_kinematics: object = None
    given_rows: list | None = None

    @cached_property
    def kinematics(self):
        from ..model import simulate

        return self.given_kinematics or simulate(self.design, 720)

    @cached_property
    def rows(self) -> list:
        from .constraints import evaluate

        return self.given_rows or evaluate(self.problem, self.design, self.objective, self.kinematics)

    @cached_property
    def tolerance(self):
        from .tolerance import tolerance_at

        return tolerance_at(self.problem, self.design, self.objective)


@dataclass(frozen=True)
class Objective:
    name: str
    unit: str
    sense: str  # "min" or "max"
    description: str  # what the schema and the README say
    exact: Callable  # Judged -> float, in unit
    term: Callable | None = None  # Terms -> (value, minimised); None: reached via searched_as + refine
    searched_as: str | None = None  # the objective the NLP searches first
    refine: Callable | None = None  # (problem, SolveResult) -> SolveResult, from that search
    stroke_is_minimum: bool = False  # the stroke target is a floor (no stroke_max)
    stages: tuple = ("search", "optimize", "cam")

    def better(self, a: float, b: float | None) -> bool:
        """Is value ``a`` better than ``b`` (None: nothing yet)?"""
        return b is None or (a > b if self.sense == "max" else a < b)


# --- NLP terms ---------------------------------------------------------------


def _min_mismatch_term(t):
    from ..model.symbolic import pair_sum_function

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


def _min_peak_tension_term(t):
    from ..loads.design_term import peak_tension_term

    return peak_tension_term(t)


def _min_rms_current_term(t):
    from ..loads.design_term import rms_current_term

    return rms_current_term(t)


# --- exact values ------------------------------------------------------------


def _peak_um(j: Judged) -> float:
    return 1e3 * j.kinematics.stuck_slack_peak


def _least_margin(j: Judged) -> float:
    return min(r["normalised_margin"] for r in j.rows if r["kind"] == "sizing")


def _stroke_deg(j: Judged) -> float:
    return float(np.degrees(j.kinematics.stroke_left))


_LOADS_JUDGED: dict = {}  # (problem, design) -> the loads stage's summary; a search's starts share optima


def _loads_summary(j: Judged) -> dict:
    """The loads stage's summary of the circle at the problem's frequency: the
    periodic solve at the stage's nodes, judged by solve_ivp. Starts that
    converge to the same optimum (to 1e-6 mm, far below any effect on the
    loads; IPOPT's optima from different starts differ by ~1e-8) are judged once."""
    from ..loads.params import load_model
    from ..loads.rollers import CircleRoller
    from ..loads.run import solve_loads

    key = (id(j.problem), tuple(round(float(v), 6) for v in j.design.as_dict().values()))
    hit = _LOADS_JUDGED.get(key)
    if hit is None or hit[0] is not j.problem:
        r = solve_loads(j.problem, CircleRoller(j.design), load_model(j.problem, "frequency"))
        if len(_LOADS_JUDGED) > 64:
            _LOADS_JUDGED.clear()
        hit = _LOADS_JUDGED[key] = (j.problem, r.summary())
    return hit[1]


def _peak_tension(j: Judged) -> float:
    """The loads stage's judged peak tension (solve_ivp from the periodic state)."""
    return _loads_summary(j)["tension_peak_N"]


def _rms_current(j: Judged) -> float:
    """The loads stage's judged RMS motor current."""
    return _loads_summary(j)["current_rms_mA"]


def _centre(problem, result):
    """From the max_margin optimum to the centre of the linearised feasible region."""
    from .constraints import evaluate
    from .tolerance import centre_design

    design, tol, steps, converged = centre_design(problem, result.design)
    result.design = design
    result.constraints = evaluate(problem, design, "max_tolerance")
    result.iterations += steps
    result.objective = {"name": "max_tolerance", "value": tol.t_mm, "unit": "mm"}
    result.exit_status = "Solve_Succeeded" if converged else "Maximum_Iterations_Exceeded"
    result.message += f"; then {steps} Chebyshev-centre steps"
    return result


_ROWS = (
    Objective("min_mismatch", "um", "min", "smallest peak stuck/slack at the required stroke",
              _peak_um, _min_mismatch_term),
    Objective("max_margin", "-", "max", "largest smallest normalised sizing margin",
              _least_margin, _max_margin_term),
    Objective("min_width", "mm", "min", "smallest 2 (r0 + r3)",
              lambda j: 2 * (j.design.r0 + j.design.r3), _min_width_term),
    Objective("max_stroke", "deg", "max", "largest stroke (the target is a minimum)",
              _stroke_deg, _max_stroke_term, stroke_is_minimum=True),
    Objective("min_peak_tension", "N", "min",
              "smallest peak string tension of the circle at loads.operating's frequency (loads model in the NLP)",
              _peak_tension, _min_peak_tension_term),
    Objective("min_rms_current", "mA", "min",
              "smallest RMS motor current of the circle at loads.operating's frequency (loads model in the NLP)",
              _rms_current, _min_rms_current_term),
    Objective("max_tolerance", "mm", "max", "largest manufacturing tolerance t",
              lambda j: j.tolerance.t_mm, searched_as="max_margin", refine=_centre,
              stages=("optimize", "cam")),
)
OBJECTIVES = {o.name: o for o in _ROWS}
NAMES = tuple(OBJECTIVES)


def describe() -> str:
    """The schema's (and README's) text of the `objective` field."""
    return "; ".join(f"{o.name}: {o.description} [{o.unit}]" for o in _ROWS)


def objective(name: str, stage: str | None = None) -> Objective:
    """The row of ``name``; a UserError when ``stage`` does not support it."""
    try:
        o = OBJECTIVES[name]
    except KeyError:
        raise UserError(f"objective {name!r}: unknown; use one of {', '.join(NAMES)}") from None
    if stage is not None and stage not in o.stages:
        raise UserError(f"objective {name}: not supported by the {stage} stage (only {', '.join(o.stages)})")
    return o
