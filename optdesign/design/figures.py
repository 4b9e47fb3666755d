"""What the optimize stage's report draws beyond the Outcome, each a library
call a Study makes once and keeps (report/ only draws it): the slices of the
design space through the optimum, the robust design's backed-off margins,
the article's Figure 5 region, and the parts page's Monte Carlos."""

from dataclasses import dataclass

import numpy as np

from ..model.batch import stroke_and_peak
from ..problem.schema import VARIABLES, Problem
from .constraints import Quantities, constraints_for, margins_on, stroke_deg
from .optimize import Outcome
from .propagation import first_order
from .yield_ import monte_carlo


def ties_d_to_span(problem: Problem, centre: dict, xname: str, yname: str) -> bool:
    """Where the span limit binds at ``centre`` and d is not on an axis, d
    follows it (d = D_span/2 - r1), as in the article's Figure 5; a plain
    slice would shrink the region to the line r1 = const."""
    at_limit = abs(2 * (centre["d"] + centre["r1"]) - problem.envelope.D_span) < 1e-6
    return at_limit and "d" not in (xname, yname) and "r1" in (xname, yname)


FIXED_SPAN = 0.5  # mm either side of a fixed variable's value on a region plot


def slice_margins(problem: Problem, objective: str, centre: dict, xname: str, yname: str, n: int = 81):
    """Grid over the bounds of (x, y), the other variables at ``centre``
    (d tied to the span limit where ties_d_to_span says so).

    Returns X, Y, stroke_deg, {constraint: margin}, peak stuck/slack [um];
    NaN where no loop closes."""
    b = problem.bounds

    def axis(name):  # a fixed variable (equal bounds): the region round its value, +-FIXED_SPAN
        lo, hi = getattr(b, name).lower, getattr(b, name).upper
        return np.linspace(max(lo - FIXED_SPAN, 0.0), hi + FIXED_SPAN, n) if lo == hi else np.linspace(lo, hi, n)

    X, Y = np.meshgrid(axis(xname), axis(yname))
    v = {k: np.full(X.shape, float(centre[k])) for k in VARIABLES}
    v[xname], v[yname] = X, Y
    if ties_d_to_span(problem, centre, xname, yname):
        v["d"] = problem.envelope.D_span / 2 - v["r1"]
    closes = (v["r0"] + v["r3"] + v["r1"] < v["d"]) & (v["r0"] > 0) & (v["r1"] > 0)
    stroke, peak = np.full(X.shape, np.nan), np.full(X.shape, np.nan)
    P = np.array([v["r0"][closes], v["r1"][closes], v["r3"][closes], v["d"][closes]])
    if P.size:
        L = 2 * P[3] + 20.0  # L only shifts the angle; long enough to reach
        exact, peak_mm = stroke_and_peak(np.vstack([P, L]), 120)
        peak[closes] = 1e3 * peak_mm
        stroke[closes] = stroke_deg(problem, P[0], P[1], lambda: np.degrees(exact))
    q = Quantities(v["r0"], v["r1"], v["r3"], v["d"], problem.design.L, stroke)
    return X, Y, stroke, margins_on(constraints_for(problem, objective), q, closes), peak


def backed_off(problem: Problem, point) -> dict:
    """What the region plots draw of a robust design (design.robust.Point):
    its dimensions, and each backed-off boundary margin = k sigma_g, with
    sigma_g from first-order propagation at the robust design."""
    sigma = first_order(problem, point.design)["sigma"]
    return {"design": point.design.as_dict(), "k": point.k, "offset": {n: point.k * s for n, s in sigma.items()}}


def figure5_region(problem: Problem, n: int = 301):
    """The article's Figure 5: the (r1, r3) region of its simplified system,
    Eq. 11 (stroke fixed through Eq. 14, d from the span) with Eq. 12:
    (r1, r3, {rule: margin}, where every rule holds, k_r, the target stroke [deg])."""
    env, man = problem.envelope, problem.manufacturing
    target = problem.stroke.target_deg if problem.stroke else 160.0
    kr = (target - 0.3) / 112.5
    r1, r3 = np.meshgrid(np.linspace(0.5, 3.0, n), np.linspace(0.5, 3.0, n))
    d = env.D_span / 2 - r1
    rules = {
        f"2({kr:.3f} r1 + r3) ≤ D_width": env.D_width - 2 * (kr * r1 + r3),
        "2 r1 ≤ D_width": env.D_width - 2 * r1,
        f"{1 + kr:.3f} r1 + r3 < {problem.collision_margin:g} d": problem.collision_margin * d - ((1 + kr) * r1 + r3),
        f"r1 ≥ {man.r1_min:g}": r1 - man.r1_min,
        f"r3 ≥ {man.r3_min:g}": r3 - man.r3_min,
    }
    ok = np.all([m >= 0 for m in rules.values()], axis=0)
    return r1, r3, rules, ok, kr, target


PARTS_SAMPLES = 4000  # builds per design and parts model on the parts page


def parts_yields(problem: Problem, designs: list, samples: int = PARTS_SAMPLES) -> list:
    """Shared against independent parts (issue 13): for each (label, design),
    (label, {parts: its Monte Carlo YieldResult}) when left and right parts err
    together and when they err apart (the bearing one part, each roller and string its own)."""
    rows = []
    for label, design in designs:
        row = {}
        for parts in ("shared", "independent"):
            pr = problem.model_copy(update={"tolerances": problem.tolerances.model_copy(update={"parts": parts})})
            row[parts] = monte_carlo(pr, design, samples)
        rows.append((label, row))
    return rows


@dataclass
class DesignFigures:
    """What report.pdf draws that the Outcome does not hold."""

    regions: dict  # (x, y) -> slice_margins
    tied: dict  # (x, y) -> ties_d_to_span
    robust: dict | None  # backed_off of the robust design
    figure5: tuple  # figure5_region
    parts: list | None  # parts_yields of the baseline, the nominal optimum and the robust design


def robust_designs(o: Outcome) -> list:
    """(label, YieldResult, peak [um], marker) of the robust page: the baseline, the nominal optimum, the robust design."""
    rob = o.robust
    designs = [("baseline", rob.baseline, 1e3 * o.baseline.kinematics.stuck_slack_peak, "s"),
               ("nominal optimum", rob.nominal, 1e3 * o.optimum.kinematics.stuck_slack_peak, "*")]
    if rob.search.point is not None:
        designs.append(("robust design", rob.search.point.mc, rob.search.point.peak_um, "D"))
    return designs


def design_figures(o: Outcome) -> DesignFigures:
    """The report's grids and Monte Carlos of a successful optimize Outcome."""
    at = o.optimum.design.as_dict()
    regions = {(x, y): slice_margins(o.problem, o.problem.objective, at, x, y) for x, y in o.problem.plots}
    point = o.robust.search.point if o.robust is not None else None
    parts = (parts_yields(o.problem, [(label, mc.design) for label, mc, _, _ in robust_designs(o)])
             if o.robust is not None else None)
    return DesignFigures(regions, {xy: ties_d_to_span(o.problem, at, *xy) for xy in regions},
                         backed_off(o.problem, point) if point is not None else None, figure5_region(o.problem), parts)
