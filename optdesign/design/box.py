"""What the bounds alone rule out, before any NLP: the sizing rules that no
design inside the search box meets (fixed variables make this common)."""

import itertools

import numpy as np

from ..problem.schema import VARIABLES, Problem
from .constraints import Quantities, constraints_for


def box_misfits(problem: Problem) -> list[dict]:
    """A row (as constraints.evaluate's, at the box's least-violating corner)
    for each sizing rule that fails at every point of the bounds. The rules
    that do not read the stroke (Eqs. 9, 10, 12) are affine in (r0, r1, r3, d),
    so their least violation over the box is at one of its corners."""
    b = problem.bounds
    corners = [Quantities(**dict(zip(VARIABLES, x)), L=b.L.upper, stroke_deg=np.nan) for x in
               itertools.product(*[sorted({getattr(b, n).lower, getattr(b, n).upper}) for n in VARIABLES])]
    out = []
    for c in constraints_for(problem, view="kinematic"):
        if c.kind != "sizing":
            continue
        with np.errstate(invalid="ignore"):
            m = [float(np.min(c.margin(q))) for q in corners]
        i = int(np.argmax(m))
        if np.all(np.isfinite(m)) and m[i] < 0:  # a stroke-free rule that no corner, so no design, meets
            out.append({"name": c.name, "equation": c.equation, "text": c.text, "kind": c.kind, "sense": c.sense,
                        "unit": c.unit, "value": float(c.value(corners[i])), "bound": float(c.bound(corners[i])),
                        "margin": m[i], "normalised_margin": m[i] / c.scale, "active": False, "violated": True})
    return out


def box_message(rows: list[dict]) -> str:
    """'bearing_width (Eq. 10: ...) by at least 0.5 mm; ...' of box_misfits' rows."""
    return "; ".join(f"{r['name']} ({r['equation']}: {r['text']}) by at least {-r['margin']:.4g} {r['unit']}"
                     for r in rows)
