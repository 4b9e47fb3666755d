"""The sizing constraints (the article's Eqs. 6-12) as named data.

Each constraint is ``value <= bound`` or ``value >= bound``; value and bound
are functions of the design quantities and work on numbers and on CasADi
symbols alike, so the same list drives the NLP, the tolerance LP, the region
plots and the report tables.
"""

from collections.abc import Callable
from dataclasses import dataclass, replace

import casadi as ca
import numpy as np

from .. import objectives_catalog
from ..geometry import backend as B
from ..loads.model import string_wing_modes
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
    loaded: tuple | None = None  # stroke.judged: loaded: one dict per operating point (design/loaded.py)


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
    sense: str  # "<=", ">=", or "in" (bound: (lower, upper))
    unit: str
    scale: float  # natural size, for normalised margins and NLP scaling
    kind: str  # "sizing" (Eqs. 6-12), "requirement" (the stroke), "closure"
    # A limit on the drawing, not on the part as built (what can be made, a
    # search bound): Monte Carlo does not judge it and the robust search
    # does not back it off. The built part's closure is judged instead.
    nominal: bool = False

    loaded: bool = False  # written in Quantities.loaded: one entry per operating point (and harmonic)

    @property
    def relaxed_by(self) -> tuple[str, ...]:
        """Problem-file settings that loosen this constraint (for failure messages)."""
        if self.loaded and self.name == "wingtip_clearance":
            return LOADED_RELAX
        return RELAXED_BY.get(self.name, ())

    def margin(self, q):
        v, b = self.value(q), self.bound(q)
        if self.sense == "in":  # a band (lo, hi): both margins, the lower ones first
            return ca.vertcat(v - b[0], b[1] - v) if isinstance(v, ca.MX) else np.concatenate([v - b[0], b[1] - v])
        return b - v if self.sense == "<=" else v - b


# The problem-file settings that loosen each constraint: a failure names them.
RELAXED_BY = {
    "bearing_width": ("envelope.D_width",),
    "roller_width": ("envelope.D_width",),
    "span": ("envelope.D_span",),
    "collision": ("collision_margin",),
    "wingtip_clearance": ("wing.redundancy", "stroke.tolerance_deg", "wing.clearance_reading"),
    "flapping_span": ("envelope.D_flapping_span", "wing.length"),
    "roller_min": ("manufacturing.r1_min",),
    "bearing_min": ("manufacturing.r3_min",),
    "stroke_min": ("stroke.target_deg", "stroke.tolerance_deg"),
    "stroke_max": ("stroke.target_deg", "stroke.tolerance_deg"),
    "string_reaches": ("bounds.L",),
    "loaded_stroke": ("stroke.target_deg", "stroke.tolerance_deg", "loads.points", "loads.string.pretension_um"),
    "mode_separation": ("stroke.separation", "stroke.harmonics", "loads.points", "loads.string.stiffness"),
    # the cam and co-design NLPs' named rows (cam/rows.py, cam/transcription.py, codesign/nlp.py)
    "axle_clearance": ("cam.axle_wall", "loads.losses.axle_radius", "manufacturing.r1_min"),
    "wrap": ("cam.max_wrap_turns",),
    "radius_of_curvature": ("manufacturing.min_radius_of_curvature",),
    "envelope_inner": ("cam.min_radius",),
    "envelope_outer": ("cam.max_radius",),
    "stroke_window": ("cam.stroke_tolerance_deg", "stroke.tolerance_deg"),
    "stroke_window_lo": ("cam.stroke_tolerance_deg",),
    "stroke_window_hi": ("cam.stroke_tolerance_deg",),
    "stroke_at_turning_nodes": ("cam.stroke_tolerance_deg",),
}
RELAXED_BY |= {f"{name}_backed_off": (*hints, "tolerances.yield", "tolerances")  # the co-design's backed-off rows
               for name, hints in list(RELAXED_BY.items())}
LOADED_RELAX = ("wing.redundancy", "stroke.tolerance_deg", "wing.clearance_reading", "loads.points")


def theta_allow_max_deg(problem: Problem, d, r1):
    """Allowed flapping angle (Eq. 8) under the problem's reading [deg]."""
    w = problem.wing
    if w.clearance_reading == "fixed":
        return w.theta_allow_max_deg
    # A spar shorter than d never reaches the mirror plane: no limit (360 deg, the formula's value at
    # d = l_w + r1); clipped just below 1 so that acos' stays finite (a NaN gradient broke the LP).
    return DEG * (2.0 * B.pi - 2.0 * B.acos(B.fmin(d / (w.length + r1), 1.0 - 1e-12)))


def judged_loaded(problem: Problem) -> bool:
    """stroke.judged: loaded (the band on the loaded stroke at every operating point)."""
    return problem.stroke is not None and problem.stroke.judged == "loaded"


def kinematic_twin(problem: Problem) -> Problem:
    """The problem with its band on the kinematic stroke (stroke.judged: kinematic)."""
    return problem.model_copy(update={"stroke": problem.stroke.model_copy(update={"judged": "kinematic"})})


def modes(k, I_wing, r1, K_keeper=None):
    """The string-wing modes [Hz] of a circle (lever arm 2 r1): one loop taut,
    sqrt(k a^2 / (2 I_w)) / 2 pi (LoadModel.mode_frequency), and both (sqrt 2
    higher); with a compliant phase keeper (K_keeper [N mm/rad]) its four
    modes (loads.model.string_wing_modes)."""
    return string_wing_modes(k * (2.0 * r1) ** 2, I_wing, K_keeper)


def _entries(rows):
    """Numbers: an array (the worst is reported); CasADi: a column the NLP holds entry by entry."""
    if any(isinstance(r, (ca.MX, ca.SX)) for r in rows):
        return ca.vertcat(*rows)
    return np.array([float(r) for r in rows])


def loaded_constraints(problem: Problem, objective: str) -> list[Constraint]:
    """stroke.judged: loaded: the stroke band on the loaded stroke at every
    operating point (loaded_stroke), the crank harmonics away from the
    string-wing modes (mode_separation), and the wingtip rule on each loaded
    half-stroke (design/loaded.py gives Quantities.loaded)."""
    st, wing = problem.stroke, problem.wing
    target, tol = st.target_deg, st.tolerance_deg
    lo, hi = target - (tol or 0.0), (None if tol is None or objectives_catalog.INFO[objective].stroke_is_minimum
                                     else target + tol)
    band = f">= {lo:g} deg" if hi is None else f"in [{lo:g}, {hi:g}] deg"

    def separation(q):  # |n f / f_mode - 1| for every point, harmonic and mode
        rows = []
        for pt in q.loaded:
            for f_mode in modes(pt["k"], pt["I_wing"], q.r1, pt.get("K_keeper")):
                rows += [abs(n * pt["frequency"] / f_mode - 1.0) for n in range(1, st.harmonics + 1)]
        return _entries(rows)

    c = []
    if wing.clearance_reading != "none":
        k = wing.redundancy
        c.append(Constraint(
            "wingtip_clearance", "Eqs. 7-8, loaded",
            f"2 x each loaded half-stroke <= {k:g} theta_allow_max ({wing.clearance_reading}), every point",
            lambda q: _entries([2.0 * pt[h] for pt in q.loaded for h in ("upper", "lower")]),
            lambda q: k * theta_allow_max_deg(problem, q.d, q.r1), "<=", "deg", 180.0, "sizing", loaded=True))
    strokes = lambda q: _entries([pt["stroke"] for pt in q.loaded])  # noqa: E731
    c.append(Constraint("loaded_stroke", "Eq. 11, loaded (new)", f"loaded stroke {band} at every point",
                        strokes, (lambda q: lo) if hi is None else (lambda q: (lo, hi)), ">=" if hi is None else "in",
                        "deg", 180.0, "requirement", loaded=True))
    c.append(Constraint("mode_separation", "new",
                        f"|n f / f_mode - 1| >= {st.separation:g}, n = 1..{st.harmonics}, one loop taut and "
                        "both, every point", separation, lambda q: st.separation, ">=", "-", 1.0, "sizing",
                        loaded=True))
    return c


def constraints_for(problem: Problem, objective: str | None = None, view: str | None = None) -> list[Constraint]:
    """The problem's constraints; under max_stroke the target is only a minimum.

    Under stroke.judged: loaded the ``view`` says which: "loaded" (the design
    NLP and the judge: the band on the loaded stroke, design/loaded.py),
    "kinematic" (the article's rules on the kinematic stroke: where the design
    NLP's starts are projected), or "sizing" and None (what a built part is judged by where
    no loads model runs, the tolerance LP, the Monte Carlo, the region plots:
    the sizing rules and the closure, without the stroke band)."""
    objective = objective or problem.objective
    if judged_loaded(problem) and view != "kinematic":
        kin = [c for c in constraints_for(problem, objective, "kinematic") if c.kind != "requirement"]
        if view != "loaded":
            return kin
        extra = {c.name: c for c in loaded_constraints(problem, objective)}
        rules = [extra.pop(c.name, c) for c in kin]  # the wingtip rule on the loaded half-strokes, in its place
        return rules[:-1] + list(extra.values()) + rules[-1:]  # the band and the modes before the closure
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
    view = None
    if judged_loaded(problem):
        from .loaded import judged_points  # the loads stage: imported where used

        q, view = replace(q, loaded=judged_points(problem, design)), "loaded"
    rows = []
    for c in constraints_for(problem, objective, view):
        value, bound, at = _worst(c, q) if c.loaded else (float(c.value(q)), float(c.bound(q)), None)
        margin = float(np.min(c.margin(q)))
        rows.append({
            "name": c.name,
            "equation": c.equation,
            "text": c.text,
            "kind": c.kind,
            "sense": c.sense,
            "unit": c.unit,
            "value": value,
            "bound": bound,
            "margin": margin,
            "normalised_margin": margin / c.scale,
            "active": abs(margin / c.scale) <= ACTIVE_TOL,
            "violated": margin / c.scale < -ACTIVE_TOL,
            **({"point": at} if at is not None else {}),
        })
    return rows


def _worst(c: Constraint, q: Quantities):
    """(value, bound, point name) of a loaded constraint's worst entry (entries point by point;
    a band's lower margins first)."""
    m = np.asarray(c.margin(q), float)
    v, b, P = np.asarray(c.value(q), float), c.bound(q), len(q.loaded)
    i = int(np.argmin(m))
    if c.sense == "in":
        return float(v[i % P]), float(b[i // P]), q.loaded[i % P]["name"]
    return float(v[i]), float(b), q.loaded[i // (m.size // P)]["name"]
