"""The periodic steady state of one crank turn as ONE NLP (direct collocation),
and its judge: scipy's solve_ivp over several turns from the NLP's state.

The crank angle is the independent variable: x(alpha) on N nodes of a full
turn, X = opti.variable(n, N); compressed Hermite-Simpson closes the gap
between consecutive nodes, and node N is node 0 (periodicity). Warm start:
the kinematic solution (beta the mean of the two taut flapping angles, the
crank at the set frequency or the motor's no-load speed).
"""

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from .. import limits
from ..model.kinematics import crank_grid
from ..solvers import Header, ParametricNLP
from ..solvers.blocks import block_jacobian
from ..solvers.buffered import Buffered
from ..solvers.collocation import hermite_simpson_gap, hermite_simpson_periodic
from ..solvers.opti import Block
from .model import (
    JET,
    LOSSES,
    OUTPUTS,
    LoadModel,
    as_vector,
    jet_function,
    jets,
    loads_node_function,
    node_function,
    numeric_jet,
    parameter_count,
    state_names,
)


def kinematic_beta(roller, alpha) -> np.ndarray:
    """Mean of the two taut flapping angles: the quasi-static, lossless answer
    when both loops are taut and equally stiff."""
    th_l = np.asarray(roller.taut(alpha, "left")[0], float)
    th_r = np.asarray(roller.taut(alpha, "right")[0], float)
    return 0.5 * ((roller.theta0["left"] - th_l) + (th_r - roller.theta0["right"]))


def spectral_derivative(y, period=2 * np.pi):
    n = y.size
    k = np.fft.rfftfreq(n, d=period / n) * 2 * np.pi
    F = np.fft.rfft(y) * 1j * k
    if n % 2 == 0:
        F[-1] = 0.0
    return np.fft.irfft(F, n)


def no_load_speed(m: LoadModel) -> float:
    mo = m.motor
    i = mo.I0  # free running: k_t (i - I0) = b N omega, i = (V - k_e N omega) / R
    for _ in range(20):
        omega = (m.voltage - mo.R * i) / (1e-3 * mo.kt * mo.N)
        i = mo.I0 + mo.b * mo.N * omega / mo.kt
    return omega


def warm_start(roller, m: LoadModel, alpha) -> np.ndarray:
    beta = kinematic_beta(roller, alpha)
    omega = 2 * np.pi * m.frequency if m.drive == "frequency" else 0.8 * no_load_speed(m)
    rows = [beta, omega * spectral_derivative(beta)]
    if m.drive == "voltage":
        rows.append(np.full(alpha.size, omega))
    if m.keeper:  # the right wing starts where the left one is
        rows += rows[:2]
    return np.vstack(rows)


JETS_KEPT = 96  # a roller's jets on a grid (23 x N numbers) and its numeric jet function, kept per process
_KEPT: dict = {}


def kept(roller, what, make):
    """``make()`` for this roller, made once per process for a roller with numbers
    (Roller.key: a sweep's 24 points and a design's five share one roller's jets)."""
    numbers = roller.key() if hasattr(roller, "key") else None
    if numbers is None:
        return make()
    key = (numbers, what)
    if key not in _KEPT:
        while len(_KEPT) >= JETS_KEPT:
            _KEPT.pop(next(iter(_KEPT)))  # the oldest
        _KEPT[key] = make()
    return _KEPT[key]


@dataclass
class PeriodicState(Header):
    """The collocation's periodic state, under its solve's header."""

    alpha: np.ndarray = None  # nodes [rad]
    x: np.ndarray = None  # states at the nodes (n x N)
    out: np.ndarray = None  # OUTPUTS at the nodes (len(OUTPUTS) x N)
    drive: str = "frequency"

    def series(self, name):
        return self.out[OUTPUTS.index(name)]


# A square system: with a zero objective the Lagrangian's Hessian plays no part
# in the Newton step, so none is built (building it cost 5 s at 360 nodes); the
# MX graph over a mapped node function is not expanded (inlined SX: 3-5 s).
SOLVE = {"max_iter": 200, "tol": 1e-10, "expand": False, "hessian_approximation": "limited-memory"}


@lru_cache(maxsize=8)
def _transcription(drive: str, N: int, bearings: str = "shared", keeper: bool = False) -> ParametricNLP:
    """The NLP for one drive and node count, built once (0.1 s): jets, state
    scales and the model's numbers are parameters, so sweeps and other designs
    only set values. Unknowns: the scaled states at the nodes. It is a
    ``solvers.ParametricNLP`` rather than an Opti: Opti's scales are fixed
    numbers, here they are parameters, and a sweep re-solves it hundreds of
    times with only new values."""
    n = len(state_names(drive, keeper))
    h = 2 * np.pi / N
    xs = ca.MX.sym("x", n, N)
    scale = ca.MX.sym("scale", n)
    jet_k, jet_m = ca.MX.sym("jet_k", JET, N), ca.MX.sym("jet_m", JET, N)
    P = ca.MX.sym("P", parameter_count(keeper))
    X = xs * ca.repmat(scale, 1, N)
    gap, _ = hermite_simpson_periodic(loads_node_function(drive, bearings, keeper).map(N), X, (jet_k, P), (jet_m, P), h)
    p = ca.vertcat(scale, ca.vec(jet_k), ca.vec(jet_m), P)
    # the Jacobian by interval: each gap sees its two nodes (21 ms an evaluation through the MX map)
    nxt = [(k + 1) % N for k in range(N)]
    block = Block(_interval_rows(drive, N, bearings, keeper), ca.vertcat(xs, xs[:, nxt]),
                  ca.vertcat(ca.repmat(scale, 1, N), jet_k, jet_k[:, nxt], jet_m, ca.repmat(P, 1, N)),
                  n * np.arange(N) + np.arange(n)[:, None], [])
    _, J, _ = block_jacobian(block, ca.vec(xs))
    return ParametricNLP("loads_periodic", ca.vec(xs), p, ca.vec(gap / ca.repmat(scale * h, 1, N)), jacobian=J,
                         **SOLVE)


def _interval_rows(drive: str, N: int, bearings: str, keeper: bool) -> ca.Function:
    """One interval's rows of _transcription: (u = [x_k, x_k+1] scaled, q = [scale,
    jet_k, jet_k+1, jet at the midpoint, P]) -> its gap / (scale h)."""
    n, h = len(state_names(drive, keeper)), 2 * np.pi / N
    u, q = ca.SX.sym("u", 2 * n), ca.SX.sym("q", n + 3 * JET + parameter_count(keeper))
    scale, jk, jn, jm, P = ca.vertsplit(q, [0, n, n + JET, n + 2 * JET, n + 3 * JET, q.numel()])
    xk, xn = u[:n] * scale, u[n:] * scale
    f = loads_node_function(drive, bearings, keeper)
    gap = hermite_simpson_gap(f, xk, xn, f(xk, jk, P)[0], f(xn, jn, P)[0], (jm, P), h)
    return ca.Function("loads_interval", [u, q], [gap / (scale * h)])


def collocation(roller, m: LoadModel, nodes: int = 360, x0=None) -> PeriodicState:
    """The periodic state: every collocation gap closed (a square system; IPOPT
    with a zero objective). The voltage drive keeps omega above 5 % of its start."""
    N = nodes
    alpha = crank_grid(N)
    X0 = warm_start(roller, m, alpha) if x0 is None else np.asarray(x0, float)
    n = X0.shape[0]
    sc = np.array([max(float(np.max(np.abs(X0[i]))), 1e-3) for i in range(n)])
    jk = kept(roller, ("nodes", N), lambda: np.asarray(jets(roller, alpha)))
    jm = kept(roller, ("midpoints", N), lambda: np.asarray(jets(roller, alpha + np.pi / N)))
    Pv = np.asarray(as_vector(m), float)
    lbx = np.full((n, N), -np.inf)
    if m.drive == "voltage":
        lbx[2] = 0.05 * X0[2].min() / sc[2]
    sol = _transcription(m.drive, N, m.bearings, m.keeper).solve(
        x0=(X0 / sc[:, None]).ravel(order="F"), p=np.concatenate([sc, jk.ravel(order="F"), jm.ravel(order="F"), Pv]),
        lbx=lbx.ravel(order="F"))
    Xv = sol.x.reshape(n, N, order="F") * sc[:, None]
    out = np.asarray(node_function(m).map(N)(Xv, jk, Pv)[1], float)
    return PeriodicState(success=sol.success, exit_status=sol.exit_status, iterations=sol.iterations,
                         time_s=sol.time_s, alpha=alpha, x=Xv, out=out, drive=m.drive)


@dataclass
class LoadsJudgement:
    alpha: np.ndarray
    x: np.ndarray  # the last turn's states at the nodes
    out: np.ndarray
    time: np.ndarray  # time since the last turn began [s]
    beta_error_deg: float  # max |beta_ivp - beta_nlp| over the last turn
    tension_error: float  # max |T_ivp - T_nlp| / peak T_nlp
    work: float  # crank work over the last turn [mJ]
    dissipated: float  # energy dissipated over it [mJ]
    energy_change: float  # change of the mechanism's energy over it [mJ]
    turns: int
    losses: dict = None  # energy per turn by loss (LOSSES, and "gear") [mJ]

    def series(self, name):
        return self.out[OUTPUTS.index(name)]


def relaxation_turns(m: LoadModel, arm: float = 2.4) -> float:
    """The wing's relaxation time on its damped string, 2 I_w / (c a^2) with a the loop's lever arm
    (default ~ 2.4 mm), in crank turns."""
    return 2.0 * m.I_wing / max(m.damping * arm**2, 1e-300) * m.frequency


JUDGE_DECAY = 7.0  # warm-up relaxation times before the judged turn: the start's transient down by e^-7 (~1e-3)


def judge_turns(roller, m: LoadModel, most: int) -> int:
    """The judge's turns: one judged turn after the warm-up turns in which the
    transient from the NLP's start decays by e^-JUDGE_DECAY on the wing's
    relaxation time at the roller's lever arm; at least one warm-up turn, at
    most ``most`` turns in all. A voltage drive's crank speed is an output, so
    its relaxation in turns is not known before: ``most``."""
    if m.drive != "frequency":
        return most
    warm = int(np.ceil(JUDGE_DECAY * relaxation_turns(m, roller.lever_arm())))
    return 1 + max(1, min(most - 1, warm))


def stiff(m: LoadModel) -> bool:
    """The string's damping relaxes the wing within a small part of a crank
    turn (at low frequency and high stiffness): an explicit integrator would
    take millions of steps, so the judge uses Radau there (relaxation within
    1e-3 of the turn)."""
    return relaxation_turns(m) < 1e-3 or m.k > 200.0


class Outputs:
    """OUTPUTS of the model at numeric crank angles and states: the node
    function fed the roller's exact jet at each angle."""

    def __init__(self, roller, m: LoadModel, jet=None):
        self.jet = numeric_jet(roller) if jet is None else jet  # jet: numeric_jet(roller), if made already
        self.f = node_function(m)
        self.P = np.asarray(as_vector(m), float)

    def __call__(self, alpha, x) -> np.ndarray:
        alpha = np.atleast_1d(np.asarray(alpha, float))
        x = np.asarray(x, float).reshape(-1, alpha.size)
        return np.asarray(self.f.map(alpha.size)(x, self.jet(alpha), self.P)[1], float)


def integrate(roller, m: LoadModel, x0, turns: int, alpha=None, rtol=1e-9, atol=1e-12, warm_rtol=None):
    """solve_ivp over ``turns`` crank turns from x0 at alpha = 0, with the crank's
    work, the dissipated energy, time and each loss as extra states; the last
    turn sampled at ``alpha``. The right-hand side is the node function fed
    the roller's exact jet at each angle. A voltage drive is stiff (the motor's
    electrical damping settles the crank speed in microseconds), and so is a
    string whose damping relaxes the wing within a small part of the turn:
    Radau with the exact Jacobian there. ``warm_rtol``: the turns before the last
    at that rtol (a warm-up whose only task is to settle), the last at ``rtol``;
    the result is then the last turn's."""
    from scipy.integrate import solve_ivp  # heavy (1-2 s): imported where used, so the CLI starts fast
    n = len(x0)
    f = node_function(m)
    jetf = kept(roller, "numeric jet", lambda: numeric_jet(roller))
    split = [OUTPUTS.index(f"loss_{name}") for name in LOSSES] + [OUTPUTS.index("gear_loss")]
    y = ca.SX.sym("y", n + 3 + len(split))
    a = ca.SX.sym("a")
    numeric = hasattr(roller, "jet_values")  # a cam: its series in numpy; a circle: its jet in the graph
    jet = ca.SX.sym("jet", JET) if numeric else jet_function(roller, kind=ca.SX)(a)
    dx, out = f(y[:n], jet, ca.DM(as_vector(m)))
    dt = out[OUTPUTS.index("dt_dalpha")]
    dy = ca.vertcat(dx, out[2], out[4] * dt, dt, *(out[i] * dt for i in split))
    arg = jet if numeric else a
    # solve_ivp calls these thousands of times: buffered, not converted to DM and back
    F = Buffered(ca.Function("aug", [y, arg], [dy]))  # the step's calls: no Jacobian made with each
    at = roller.jet_at if numeric else (lambda t: t)  # noqa: E731
    rhs = _counted(lambda t, z: F.vector(z, at(t)))
    if m.drive == "frequency" and not stiff(m):
        kw = {"method": "DOP853"}
    else:  # Radau, with the exact Jacobian (made only here)
        J = Buffered(ca.Function("aug_jac", [y, arg], [ca.jacobian(dy, y)]))
        kw = {"method": "Radau", "jac": lambda t, z: J(z, at(t))}
    start = 2 * np.pi * (turns - 1)
    t_eval = None if alpha is None else start + alpha
    y0 = np.concatenate([np.asarray(x0, float), np.zeros(3 + len(split))])
    if warm_rtol is not None and turns > 1:
        y0 = _ivp(solve_ivp, rhs, (0.0, start), y0, dict(kw, rtol=warm_rtol, atol=atol)).y[:, -1]
    else:
        start = 0.0
    # the interpolant of every step only without sampling angles (it cost a fifth of a judge)
    res = _ivp(solve_ivp, rhs, (start, 2 * np.pi * turns), y0,
               dict(kw, rtol=rtol, atol=atol, t_eval=t_eval, dense_output=alpha is None))
    return res, Outputs(roller, m, jetf)


def _ivp(solve_ivp, rhs, span, y0, kw):
    """solve_ivp over ``span``; RuntimeError when it fails."""
    try:
        res = solve_ivp(rhs, span, y0, **kw)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:  # Radau's LU of a non-finite Jacobian
        raise RuntimeError(f"solve_ivp failed: {exc}") from None
    if not res.success:
        raise RuntimeError(f"solve_ivp failed: {res.message}")
    return res


def _counted(rhs):
    """``rhs``, refusing (RuntimeError) its call after limits.ODE_EVALUATIONS: solve_ivp has no step limit of its
    own, and a stiff string (loads.string.smoothing_um at 1e-300) kept it running for ever (issue 27 item 6)."""
    calls = [0]

    def counted(t, z):
        calls[0] += 1
        if calls[0] > limits.ODE_EVALUATIONS:
            raise RuntimeError(f"more than {limits.ODE_EVALUATIONS} evaluations of the right-hand side "
                               f"(limits.ODE_EVALUATIONS), at crank angle {np.degrees(t):.4g} deg")
        return rhs(t, z)

    return counted


WARM_RTOL = 1e-6  # the judge's warm-up turns: 0.6 of the steps of 1e-8, and 1e-6 of a state is 5e-5 deg of beta


def judge(roller, m: LoadModel, p: PeriodicState, turns: int = 4) -> LoadsJudgement:
    """Integrate the ODE (solve_ivp, not the NLP's transcription) from the NLP's
    state at alpha = 0 for ``turns`` turns and compare the last turn with the
    NLP's orbit node by node: the warm-up turns let the ODE leave the NLP's
    start and settle on the orbit it reaches by itself, so the judged turn
    checks that the NLP's turn is the ODE's periodic orbit there (beta and the
    tensions), and its energy balance over that turn. The warm-up is integrated
    at WARM_RTOL (it only settles), the judged turn at 1e-8."""
    res, f = integrate(roller, m, p.x[:, 0], turns, np.append(p.alpha, 2 * np.pi), rtol=1e-8, warm_rtol=WARM_RTOL)
    n = p.x.shape[0]
    x = res.y[:n, :-1]
    out = f(p.alpha, x)
    start, end = res.y[:, 0], res.y[:, -1]  # the last turn begins at alpha = 0 (p.alpha[0]) and ends at 2 pi
    e = lambda y: float(f(2 * np.pi * turns, y[:n])[OUTPUTS.index("energy"), 0])  # noqa: E731
    T_nlp = p.out[:2]
    peak = float(np.max(T_nlp))
    wings = [0, n - 2] if m.keeper else [0]  # each wing's angle (a compliant keeper: the right's is x[n - 2])
    return LoadsJudgement(
        alpha=p.alpha, x=x, out=out, time=res.y[n + 2, :-1] - start[n + 2],
        beta_error_deg=float(np.degrees(np.max(np.abs(x[wings] - p.x[wings])))),
        tension_error=float(np.max(np.abs(out[:2] - T_nlp)) / peak) if peak > 0 else 0.0,
        work=float(end[n] - start[n]), dissipated=float(end[n + 1] - start[n + 1]),
        energy_change=e(end) - e(start), turns=turns,
        losses={name: float(end[n + 3 + i] - start[n + 3 + i]) for i, name in enumerate((*LOSSES, "gear"))},
    )


def quasi_static(roller, m: LoadModel, alpha, iters: int = 30):
    """No inertia, no speed: beta(alpha) with dU/dbeta = 0 (Newton on the
    mechanics' own derivatives); returns (beta, T [2 x n], dU/dalpha)."""
    from .model import mechanics

    a, b = ca.SX.sym("a"), ca.SX.sym("b")
    mech = mechanics(roller, m.lossless().with_(keeper=False), a, b, 0.0, 0.0)  # a rigid keeper: a stall check
    g = -mech["accel"] * 2 * m.I_wing  # dU/dbeta
    f = ca.Function("qs", [a, b], [g, ca.jacobian(g, b), mech["T"], mech["tau_crank"]]).map(len(alpha))
    beta = kinematic_beta(roller, alpha)
    row = np.asarray(alpha, float).reshape(1, -1)
    for _ in range(iters):
        g_, dg, _, _ = f(row, beta.reshape(1, -1))
        step = np.asarray(g_).ravel() / np.asarray(dg).ravel()
        beta = beta - step
        if np.max(np.abs(step)) < 1e-14:
            break
    _, _, T, tau = f(row, beta.reshape(1, -1))
    return beta, np.asarray(T), np.asarray(tau).ravel()


def robust_collocation(roller, m: LoadModel, nodes: int = 360, x0=None, turns: int = 4) -> PeriodicState:
    """collocation from x0 (or the kinematic start); if IPOPT fails, from the
    ODE's own state after ``turns`` turns from that start (the attracting
    orbit, when damping makes one)."""
    p = collocation(roller, m, nodes, x0=x0)
    if p.success:
        return p
    alpha = crank_grid(nodes)
    start = warm_start(roller, m, alpha)[:, 0] if x0 is None else np.asarray(x0, float)[:, 0]
    try:
        res, _ = integrate(roller, m, start, turns, alpha, rtol=1e-6, atol=1e-9)
    except RuntimeError:
        return p
    return collocation(roller, m, nodes, x0=res.y[: start.size])
