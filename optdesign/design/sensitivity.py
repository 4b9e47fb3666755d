"""Exact derivatives of the stroke and of the peak stuck/slack at a design."""

import casadi as ca
import numpy as np

from ..model import JUDGE_POINTS, Design, simulate
from ..model.symbolic import peak_gradient_function, stroke_function
from ..problem.schema import VARIABLES

_P = ca.MX.sym("p", 5)
_STROKE_JAC = ca.Function("stroke_jac", [_P], [ca.jacobian(stroke_function("left")(_P)[0], _P)])


def sensitivities(design: Design, kinematics=None) -> dict:
    """{variable: {stroke_deg_per_mm, stuck_slack_um_per_mm}} for r0, r1, r3, d."""
    p = design.as_vector()
    ds = np.degrees(np.asarray(_STROKE_JAC(p)).ravel())
    k = kinematics or simulate(design, JUDGE_POINTS)
    a_hi, a_lo = k.pair_sum_extremes
    dpeak = 1e3 * np.asarray(peak_gradient_function()(p, a_hi, a_lo)).ravel()
    return {
        n: {"stroke_deg_per_mm": float(ds[i]), "stuck_slack_um_per_mm": float(dpeak[i])}
        for i, n in enumerate(VARIABLES)
    }
