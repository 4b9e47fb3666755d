"""The loads objectives inside the design NLP: the periodic collocation of
loads/periodic.py written on the design's own CasADi variables, for the
circle at a set frequency (loads.operating.frequency_hz). Unknowns added to
the design search: the states at DESIGN_NODES crank nodes, the crank angles
of the extremes of S that fix the right roller's assembly offset, and (peak
tension) the epigraph of the peak.

What makes it solvable in seconds (issue 14, item 6; it took 188 s with 2 of
8 starts converging): each start is first moved to the nearest design that
meets the design constraints (Terms.feasible_near), and begins ON a periodic
state there (the loads stage's own collocation) with the epigraph at that
state's peak, and IPOPT's barrier starts small (mu_init), so the iterates
stay near that state instead of wandering through the string-wing resonance
in the first iterations; 40 nodes instead of 120 (the Hessian of the
expanded graph is most of the cost per iteration); every optimum is judged at
the loads stage's 360 nodes and by solve_ivp (design/objectives.py)."""

from functools import cache

import casadi as ca
import numpy as np

from ..model.kinematics import crank_grid
from ..model.symbolic import pair_sum_function
from ..solvers.collocation import hermite_simpson_gap, hermite_simpson_periodic, stationary_extremes
from .model import JET, OUTPUTS, as_vector, jet_function, jets, loads_node_function, node_function, parameter_count, state_names
from .params import load_model
from .periodic import collocation, no_load_speed, robust_collocation, warm_start
from .rollers import CircleRoller

DESIGN_NODES = 40  # the loads stage's 360 judge each optimum; ye2023's optimum within 0.005 mm of 120 nodes'
IPOPT = {"mu_init": 1e-3}  # a start on a periodic state: a small barrier keeps the iterates near it


class _Symbolic(CircleRoller):
    """A circle whose dimensions and right offset are CasADi symbols (theta_left0 = 0:
    beta's origin is free)."""

    def __init__(self, p, offset):
        self.p, self.theta0 = p, {"left": 0.0, "right": offset}


def _start(start, L, m, alpha):
    """Warm start at a start design (numbers: a start need not close): the
    crank angles of the extremes of S, the periodic state at the best assembly
    (the loads stage's own collocation at these nodes; the kinematic solution
    when it fails) and its outputs."""
    p = [start["r0"], start["r1"], start["r3"], start["d"], L]
    fine = np.linspace(0.0, np.pi, 360, endpoint=False)
    S = np.asarray(pair_sum_function().map(fine.size)(fine.reshape(1, -1), p)[0]).ravel()
    a_hi, a_lo = fine[int(np.argmax(S))], fine[int(np.argmin(S))]
    roller = _Symbolic(p, 0.5 * (S.max() + S.min()) + np.pi)
    solve = robust_collocation if m.drive == "voltage" else collocation  # a voltage drive's start: the ODE's orbit
    state = solve(roller, m, alpha.size, x0=warm_start(roller, m, alpha))
    if state.success:
        return (a_hi, a_lo), state.x, state.out
    X0 = warm_start(roller, m, alpha)
    out = np.asarray(node_function(m).map(alpha.size)(X0, jets(roller, alpha), as_vector(m))[1])
    return (a_hi, a_lo), X0, out


def assembly_offset(t):
    """theta_right0 of the kinematic best assembly on the design's variables,
    made once per NLP (every operating point shares it):
    (max S + min S) / 2 + pi, S = theta_L(a) + theta_L(a - pi), its extremes
    held at dS/dalpha = 0 (as the stroke's turning points are)."""
    if getattr(t, "_assembly", None) is None:
        guess = {}

        def extremes(s):
            key = tuple(sorted(s.items()))
            if key not in guess:
                fine = np.linspace(0.0, np.pi, 360, endpoint=False)
                S = np.asarray(pair_sum_function().map(fine.size)(fine.reshape(1, -1), t.p_at(s))[0]).ravel()
                guess[key] = fine[int(np.argmax(S))], fine[int(np.argmin(S))]
            return guess[key]

        ext = [t.variable(lambda s, i=i: extremes(s)[i], 1.0) for i in range(2)]
        hi, lo = stationary_extremes(t, "assembly", pair_sum_function(), ext[0], ext[1], t.p)
        t._assembly = 0.5 * (hi + lo) + np.pi
        t._assembly_angles = ca.vertcat(*ext)  # the intervals' blocks (by_intervals) take the offset from them
    return t._assembly


def design_jets(t, N: int):
    """The circle's jets at the N nodes and midpoints on the design's variables,
    made once per NLP and node count (every operating point shares them)."""
    made = t.__dict__.setdefault("_jets", {})
    if N not in made:
        alpha, h = crank_grid(N), 2 * np.pi / N
        p, off = ca.MX.sym("p", 5), ca.MX.sym("off")
        jf = jet_function(_Symbolic(p, off), (p, off)).map(N)
        offset = assembly_offset(t)
        made[N] = jf(alpha.reshape(1, -1), t.p, offset), jf((alpha + 0.5 * h).reshape(1, -1), t.p, offset)
        assert made[N][0].shape[0] == JET
    return made[N]


def circle_start(t, m, alpha):
    """start -> the start's (X, OUTPUTS) as numbers: the circle's periodic state at a start design (_start)."""
    return lambda s: _start(s, t.L, m, alpha)[1:]


def periodic_on_design(t, m, nodes=DESIGN_NODES, name="loads_collocation", jets=design_jets, start=circle_start):
    """The periodic state of loads model ``m`` (a set frequency, or a set voltage:
    the crank speed omega a third state, the period an unknown) on the design's
    variables: (X [states x nodes], OUTPUTS at the nodes as CasADi, start -> the
    start's (X, OUTPUTS) as numbers). ``jets(t, N)``: the roller's jets at the
    N nodes and midpoints on the NLP's variables (default the circle's,
    design_jets; the co-design's cam: loads.cam_term.cam_jets); ``start(t, m,
    alpha)``: start -> (X, OUTPUTS) of a periodic state there."""
    N = nodes
    alpha = crank_grid(N)
    h = 2 * np.pi / N
    cache = {}
    made = start(t, m, alpha)

    def start_of(s):
        key = tuple(sorted(s.items()))
        if key not in cache:
            cache[key] = made(s)
        return cache[key]

    t.opti.prefer(**IPOPT)
    t.start_near = t.feasible_near  # begin at a design that meets the design constraints
    jk, jm = jets(t, N)  # before the states: the unknowns it makes come first, as they always have
    if m.drive == "frequency":
        wing = 2 * np.pi * m.frequency * 1.5
        scales, lower = [1.0, wing], [None, None]
    else:
        omega = no_load_speed(m)
        wing = omega * 1.5
        scales, lower = [1.0, wing, omega], [None, None, 0.05 * 0.8 * omega]  # omega above 5 % of its start
    if m.keeper:  # the right wing's own (beta, v) after the drive's states
        scales, lower = scales + [1.0, wing], lower + [None, None]
    assert len(scales) == len(state_names(m.drive, m.keeper))
    rows = [t.variable(lambda s, i=i: start_of(s)[0][i], scales[i], lower=lower[i], n=N) for i in range(len(scales))]
    X = ca.horzcat(*rows).T
    P = np.asarray(as_vector(m), float)
    assert P.size == parameter_count(m.keeper)
    gap, (_, out) = hermite_simpson_periodic(node_function(m).map(N), X, (jk, P), (jm, P), h)
    blocked = jets is design_jets  # the blocks rebuild the circle's jets; a cam's rows keep the whole graph's
    first_row = t.opti.rows if blocked else None
    t.constrain(name, ca.vec(gap / ca.repmat(ca.DM(scales) * h, 1, N)), lower=0.0, upper=0.0)
    if blocked:
        by_intervals(t, m, X, P, scales, first_row, gap)
    return X, out, start_of


@cache
def interval_rows(N: int, drive: str, bearings: str, keeper: bool) -> ca.Function:
    """One collocation interval's rows as the NLP's (its scaled gap), on its
    own unknowns: (u = [x_k, x_{k+1}, r0, r1, r3, d, the crank angles of S's
    extremes], q = [alpha_k, alpha_{k+1}, the midpoint's alpha, L, the
    states' scales, P]) -> gap / (scale h). The offset, the jets and the node
    function are periodic_on_design's own (assembly_offset, design_jets)."""
    h, n = 2 * np.pi / N, len(state_names(drive, keeper))
    u, q = ca.SX.sym("u", 2 * n + 6), ca.SX.sym("q", 4 + n + parameter_count(keeper))
    p = ca.vertcat(u[2 * n:2 * n + 4], q[3])
    S = pair_sum_function()
    offset = 0.5 * (S(u[2 * n + 4], p)[0] + S(u[2 * n + 5], p)[0]) + np.pi
    ps, off = ca.SX.sym("p", 5), ca.SX.sym("off")
    jf = jet_function(_Symbolic(ps, off), (ps, off), kind=ca.SX)
    jk, jn, jm = (jf(q[i], p, offset) for i in range(3))
    node, P = loads_node_function(drive, bearings, keeper), q[4 + n:]
    xk, xn = u[0:n], u[n:2 * n]
    Fk, Fn = node(xk, jk, P)[0], node(xn, jn, P)[0]
    gap = hermite_simpson_gap(node, xk, xn, Fk, Fn, (jm, P), h)
    return ca.Function("interval_rows", [u, q], [gap / (q[4:4 + n] * h)])


def by_intervals(t, m, X, P, scales, first_row: int, gap) -> None:
    """Derivatives by collocation interval (Opti.block): each interval's gap
    rows on its own unknowns, instead of the SX Hessian of every point's
    whole collocation (5.4 of ye2023-flight's 6 CPU-s per loaded solve)."""
    n, N = X.shape
    alpha, nxt = crank_grid(N), [(k + 1) % N for k in range(N)]
    shared = ca.vertcat(t.p[:4], t._assembly_angles)
    U = ca.vertcat(X, X[:, nxt], ca.repmat(shared, 1, N))
    Q = np.vstack([alpha, alpha[nxt], alpha + 0.5 * (2 * np.pi / N), np.full(N, float(t.L)),
                   np.repeat(np.reshape(scales, (n, 1)), N, axis=1), np.repeat(np.reshape(P, (-1, 1)), N, axis=1)])
    at = first_row + n * np.arange(N) + np.arange(n)[:, None]
    t.opti.block(interval_rows(N, m.drive, m.bearings, m.keeper), U, ca.DM(Q), at, [gap])
    t.opti.rest_sx = True  # the rest reads the node Function only for dt/dalpha: SX folds it


def _periodic_outputs(t):
    """The periodic state at loads.operating's frequency: (OUTPUTS at the nodes
    as CasADi, start -> the start's OUTPUTS as numbers)."""
    _, out, start = periodic_on_design(t, load_model(t.problem, "frequency"))
    return out, lambda s: start(s)[1]


def peak_tension_term(t):
    """Peak tension of either loop [N], by its epigraph z >= T at every node."""
    out, start_out = _periodic_outputs(t)
    tensions = [OUTPUTS.index("T_left"), OUTPUTS.index("T_right")]
    z = t.variable(lambda s: 1.02 * float(np.max(start_out(s)[tensions])), 1.0, lower=0.0)
    t.constrain("peak_tension_epigraph", ca.vec(z - out[tensions, :]), lower=0.0)
    return z, z


def rms_current_term(t):
    """RMS motor current [mA] over a turn (constant crank speed: the nodes' RMS)."""
    out, _ = _periodic_outputs(t)
    i = out[OUTPUTS.index("current"), :]
    value = 1e3 * ca.sqrt(ca.sumsqr(i) / DESIGN_NODES)
    return value, value / 100.0
