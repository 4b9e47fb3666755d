"""What the bounds alone rule out, before any NLP: the sizing rules that no
design inside the search box meets (fixed variables make this common)."""

import itertools

import numpy as np

from ..problem.schema import VARIABLES, Problem
from .constraints import Quantities, constraints_for


def box_misfits(problem: Problem) -> list[str]:
    """'bearing_width (Eq. 10: ...) by at least 0.5 mm' for each sizing rule
    that fails at every point of the bounds. The rules that do not read the
    stroke (Eqs. 9, 10, 12) are affine in (r0, r1, r3, d), so their least
    violation over the box is at one of its corners."""
    b = problem.bounds
    corners = [dict(zip(VARIABLES, x)) for x in
               itertools.product(*[sorted({getattr(b, n).lower, getattr(b, n).upper}) for n in VARIABLES])]
    out = []
    for c in constraints_for(problem, view="kinematic"):
        if c.kind != "sizing":
            continue
        with np.errstate(invalid="ignore"):
            m = [float(np.min(c.margin(Quantities(**x, L=b.L.upper, stroke_deg=np.nan)))) for x in corners]
        if np.all(np.isfinite(m)) and max(m) < 0:  # a stroke-free rule that no corner, so no design, meets
            out.append(f"{c.name} ({c.equation}: {c.text}) by at least {-max(m):.4g} {c.unit}")
    return out
