"""The loads objective inside the design NLP: the periodic collocation of
loads/periodic.py written on the design's own CasADi variables, for the
circle at a set frequency (loads.operating.frequency_hz). Unknowns added to
the design search: the states at DESIGN_NODES crank nodes, the right roller's
assembly offset (a design choice here) and the peak tension's epigraph."""

import casadi as ca
import numpy as np

from ..model.kinematics import crank_grid
from ..model.symbolic import pair_sum_function
from ..solvers.collocation import hermite_simpson_periodic, stationary_extremes
from .model import FIELDS, JET, MOTOR_FIELDS, as_vector, jet_function, loads_node_function
from .params import load_model
from .periodic import warm_start
from .rollers import CircleRoller

DESIGN_NODES = 120  # fewer than the loads stage's 360: the judge re-solves the optimum at 360


class _Symbolic(CircleRoller):
    """A circle whose dimensions and right offset are CasADi symbols (theta_left0 = 0:
    beta's origin is free)."""

    def __init__(self, p, offset):
        self.p, self.theta0 = p, {"left": 0.0, "right": offset}


def _start(problem, start, L, m, alpha):
    """Warm start at a start design (numbers: a start need not close): the
    crank angles of the extremes of S, and the kinematic solution at the best
    assembly."""
    p = [start["r0"], start["r1"], start["r3"], start["d"], L]
    fine = np.linspace(0.0, np.pi, 360, endpoint=False)
    S = np.asarray(pair_sum_function().map(fine.size)(fine.reshape(1, -1), p)[0]).ravel()
    a_hi, a_lo = fine[int(np.argmax(S))], fine[int(np.argmin(S))]
    offset = 0.5 * (S.max() + S.min()) + np.pi
    return (a_hi, a_lo), warm_start(_Symbolic(p, offset), m, alpha)


def peak_tension_term(t):
    m = load_model(t.problem, "frequency")
    N = DESIGN_NODES
    alpha = crank_grid(N)
    h = 2 * np.pi / N
    cache = {}

    def start_of(s):
        key = tuple(sorted(s.items()))
        if key not in cache:
            cache[key] = _start(t.problem, s, t.L, m, alpha)
        return cache[key]

    # The kinematic best assembly, as the loads stage and its judge use it:
    # theta_right0 = (max S + min S) / 2 + pi, S = theta_L(a) + theta_L(a - pi),
    # its extremes held at dS/dalpha = 0 (as the stroke's turning points are).
    S = pair_sum_function()
    ext = [t.variable(lambda s, i=i: start_of(s)[0][i], 1.0) for i in range(2)]
    hi, lo = stationary_extremes(t, "assembly", S, ext[0], ext[1], t.p)
    offset = 0.5 * (hi + lo) + np.pi
    scales = [1.0, 2 * np.pi * m.frequency * 1.5]
    rows = [t.variable(lambda s, i=i: start_of(s)[1][i], scales[i], n=N) for i in range(2)]
    X = ca.horzcat(*rows).T
    p, off = ca.MX.sym("p", 5), ca.MX.sym("off")
    jf = jet_function(_Symbolic(p, off), (p, off)).map(N)
    jk = jf(alpha.reshape(1, -1), t.p, offset)
    jm = jf((alpha + 0.5 * h).reshape(1, -1), t.p, offset)
    assert jk.shape[0] == JET
    P = np.asarray(as_vector(m), float)
    assert P.size == len(FIELDS) + len(MOTOR_FIELDS)
    gap, (_, out) = hermite_simpson_periodic(loads_node_function("frequency").map(N), X, (jk, P), (jm, P), h)
    t.constrain("loads_collocation", ca.vec(gap / ca.repmat(ca.DM(scales) * h, 1, N)), lower=0.0, upper=0.0)
    z = t.variable(lambda s: 5.0, 1.0, lower=0.0)
    t.constrain("peak_tension_epigraph", ca.vec(z - out[:2, :]), lower=0.0)
    return z, z
