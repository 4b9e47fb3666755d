"""The sizing constraints (the article's Eqs. 6-12) as named data.

Each constraint is ``value <= bound`` or ``value >= bound``; value and bound
are functions of the design quantities and work on numbers and on CasADi
symbols alike, so the same list drives the NLP, the tolerance LP, the region
plots and the report tables.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .. import objectives_catalog
from ..geometry import backend as B
from ..model import JUDGE_POINTS, Design, simulate
from ..model.symbolic import string_needed
from ..problem import design_of
from ..problem.schema import Problem

DEG = 180.0 / np.pi
ACTIVE_TOL = 1e-5  # normalised margin below which a constraint counts as active


@dataclass(frozen=True)
class Quantities:
    """What the constraints are written in: the design and its stroke."""

    r0: object
    r1: object
    r3: object
    d: object
    L: object
    stroke_deg: object  # from the exact closure model, or Eq. 14 when asked


def eq14_stroke_deg(r0, r1):
    """The article's fitted law, Eq. 14 [deg]: the `fast` stroke model."""
    return 112.5 * r0 / r1 + 0.3


def stroke_deg(problem: Problem, r0, r1, exact: Callable[[], object]):
    """The stroke the constraints are written in [deg]; the one place where
    the stroke model is chosen: Eq. 14 under ``stroke.model: fast``, else
    ``exact()``, the exact closure model's stroke as the caller has it (a
    simulation, turning-point unknowns, a rootfinder). ``exact`` is only
    called when it is used. Numbers or CasADi symbols alike."""
    return eq14_stroke_deg(r0, r1) if uses_fast_stroke(problem) else exact()


def quantities(problem: Problem, dims, exact: Callable[[], object]) -> Quantities:
    """Quantities of ``dims`` (a mapping with r0, r1, r3, d, L: numbers,
    arrays or CasADi symbols), the stroke by ``stroke_deg``."""
    return Quantities(dims["r0"], dims["r1"], dims["r3"], dims["d"], dims["L"],
                      stroke_deg(problem, dims["r0"], dims["r1"], exact))


@dataclass(frozen=True)
class Constraint:
    name: str
    equation: str
    text: str
    value: Callable
    bound: Callable
    sense: str  # "<=" or ">="
    unit: str
    scale: float  # natural size, for normalised margins and NLP scaling
    kind: str  # "sizing" (Eqs. 6-12), "requirement" (the stroke), "closure"
    # A limit on the drawing, not on the part as built (what can be made, a
    # search bound): Monte Carlo does not judge it and the robust search
    # does not back it off. The built part's closure is judged instead.
    nominal: bool = False

    def margin(self, q):
        v, b = self.value(q), self.bound(q)
        return b - v if self.sense == "<=" else v - b


def theta_allow_max_deg(problem: Problem, d, r1):
    """Allowed flapping angle (Eq. 8) under the problem's reading [deg]."""
    w = problem.wing
    if w.clearance_reading == "fixed":
        return w.theta_allow_max_deg
    # A spar shorter than d never reaches the mirror plane: no limit (360 deg, the formula's value at
    # d = l_w + r1); clipped just below 1 so that acos' stays finite (a NaN gradient broke the LP).
    return DEG * (2.0 * B.pi - 2.0 * B.acos(B.fmin(d / (w.length + r1), 1.0 - 1e-12)))


def constraints_for(problem: Problem, objective: str | None = None) -> list[Constraint]:
    """The problem's constraints; under max_stroke the target is only a minimum."""
    objective = objective or problem.objective
    env, wing, man = problem.envelope, problem.wing, problem.manufacturing
    m = problem.collision_margin
    c = [
        Constraint("bearing_width", "Eq. 10", "2 (r0 + r3) <= D_width",
                   lambda q: 2 * (q.r0 + q.r3), lambda q: env.D_width, "<=", "mm", env.D_width, "sizing"),
        Constraint("roller_width", "Eq. 10", "2 r1 <= D_width",
                   lambda q: 2 * q.r1, lambda q: env.D_width, "<=", "mm", env.D_width, "sizing"),
        Constraint("span", "Eq. 10", "2 (d + r1) <= D_span",
                   lambda q: 2 * (q.d + q.r1), lambda q: env.D_span, "<=", "mm", env.D_span, "sizing"),
        Constraint("collision", "Eq. 10", f"r0 + r3 + r1 <= {m:g} d",
                   lambda q: q.r0 + q.r3 + q.r1, lambda q: m * q.d, "<=", "mm", env.D_span / 2, "sizing"),
    ]
    if wing.clearance_reading != "none":
        k = wing.redundancy
        c.append(Constraint(
            "wingtip_clearance", "Eqs. 7-8", f"stroke <= {k:g} theta_allow_max ({wing.clearance_reading})",
            lambda q: q.stroke_deg, lambda q: k * theta_allow_max_deg(problem, q.d, q.r1),
            "<=", "deg", 180.0, "sizing"))
    c += [
        Constraint("flapping_span", "Eq. 9", "2 (l_w + d + r1) <= D_flapping_span",
                   lambda q: 2 * (wing.length + q.d + q.r1), lambda q: env.D_flapping_span,
                   "<=", "mm", env.D_flapping_span, "sizing"),
        Constraint("roller_min", "Eq. 12", f"r1 >= {man.r1_min:g}",
                   lambda q: q.r1, lambda q: man.r1_min, ">=", "mm", 1.0, "sizing", True),
        Constraint("bearing_min", "Eq. 12", f"r3 >= {man.r3_min:g}",
                   lambda q: q.r3, lambda q: man.r3_min, ">=", "mm", 1.0, "sizing", True),
    ]
    target, tol = required_stroke(problem)
    lo = target - (tol or 0.0)
    c.append(Constraint("stroke_min", "Eq. 11", f"stroke >= {lo:g} deg",
                        lambda q: q.stroke_deg, lambda q: lo, ">=", "deg", 180.0, "requirement"))
    if tol is not None and not objectives_catalog.INFO[objective].stroke_is_minimum:
        hi = target + tol
        c.append(Constraint("stroke_max", "Eq. 11", f"stroke <= {hi:g} deg",
                            lambda q: q.stroke_deg, lambda q: hi, "<=", "deg", 180.0, "requirement"))
    L_hi = problem.bounds.L.upper
    c.append(Constraint("string_reaches", "Eqs. 1, 4", f"shortest string that reaches <= {L_hi:g}",
                        lambda q: string_needed(q.r0, q.r1, q.r3, q.d), lambda q: L_hi,
                        "<=", "mm", L_hi, "closure", True))
    return c


def margins_on(constraints, q: Quantities, closes) -> dict:
    """Each constraint's margin over arrays of quantities; NaN where no loop closes."""
    out = {}
    with np.errstate(invalid="ignore"):
        for c in constraints:
            m = np.asarray(c.margin(q), dtype=float) * np.ones(np.shape(closes))
            m[~closes] = np.nan
            out[c.name] = m
    return out


def required_stroke(problem: Problem) -> tuple[float, float | None]:
    """(target, tolerance) in degrees; without a stroke section, the baseline's."""
    if problem.stroke is not None:
        return problem.stroke.target_deg, problem.stroke.tolerance_deg
    base = simulate(design_of(problem), JUDGE_POINTS)
    return float(np.degrees(base.stroke_left)), 0.5


def uses_fast_stroke(problem: Problem) -> bool:
    return problem.stroke is not None and problem.stroke.model == "fast"


def design_quantities(problem: Problem, design: Design, kinematics=None) -> Quantities:
    """Numbers for the constraints, with the stroke model the problem asks for:
    the exact closure model, or Eq. 14 under `fast` (reports then show the
    exact stroke beside it)."""
    return quantities(problem, design.as_dict(),
                      lambda: float(np.degrees((kinematics or simulate(design, JUDGE_POINTS)).stroke_left)))


def evaluate(problem: Problem, design: Design, objective: str | None = None, kinematics=None) -> list[dict]:
    """Every constraint at ``design``: value, bound, margin, active, violated.
    ``kinematics``: simulate(design) if the caller has it already."""
    q = design_quantities(problem, design, kinematics)
    rows = []
    for c in constraints_for(problem, objective):
        margin = float(c.margin(q))
        rows.append({
            "name": c.name,
            "equation": c.equation,
            "text": c.text,
            "kind": c.kind,
            "sense": c.sense,
            "unit": c.unit,
            "value": float(c.value(q)),
            "bound": float(c.bound(q)),
            "margin": margin,
            "normalised_margin": margin / c.scale,
            "active": abs(margin / c.scale) <= ACTIVE_TOL,
            "violated": margin / c.scale < -ACTIVE_TOL,
        })
    return rows
