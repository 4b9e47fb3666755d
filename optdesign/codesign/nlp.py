"""The robust co-design as ONE NLP: geometry (r0, r1, r3, d, L) and the cam's
support function together (issue 13 item 5).

Unknowns: r0, r3, d, L; the profile's Fourier coefficients c (c[0] is the
mean radius, the roller's r1); at N crank nodes over a turn the left
roller's [theta; psi_e; psi_c]. The right roller is the point-symmetric twin
at nominal (node k + N/2), so the closure at the N nodes holds both rollers.

Constraints: closure at every node; convexity with the smallest radius of
curvature and the envelope (linear in c, as cam.transcription); each wing's
stroke in the band backed off by k sigma; every judged sizing rule backed off
by k sigma. Sigma is first order, exact: the nodes' sensitivities to every
part's error by the implicit function theorem on the closure (dx/dq =
-F_x^-1 F_q), q = (r0, r1, r3, d, L) of one side, the left and right parts
independent (the bearing's r0, r3 shared). Objective (robust.objective):
p95 = nominal peak + 1.645 sigma_peak, sigma_peak at the pair-sum extremes
of the warm start (envelope theorem), or the nominal peak alone.
"""

from dataclasses import dataclass
from functools import cache
from statistics import NormalDist

import casadi as ca
import numpy as np

from ..cam.closure import node_function
from ..cam.rows import CamRows, basis, vertex
from ..cam.run import axle_min
from ..cam.simulate import simulate_cam, solve_taut
from ..design.constraints import DEG, constraints_for, required_stroke
from ..design.margins import judged, margins
from ..design.propagation import sigmas
from ..geometry.support import FourierSupport
from ..model import PARAMS, Design, assembly
from ..model.kinematics import crank_grid
from ..problem.schema import Problem
from ..solvers import Opti
from .loaded import hold_loaded_band

CLEARANCE = 0.1  # mm between the cam's envelope and the bearing (as cam.run)
SHARED = ("r0", "r3")  # the bearing: one part for both loops
# The profile's shape (curvature, envelope) is held at PROFILE_SAMPLES normal
# angles, with the radius of curvature backed off by COARSE_ROC_MARGIN, and
# the inner envelope by COARSE_INNER_MARGIN, and
# the answer is checked at CHECK_SAMPLES (profile_holds); where it fails the
# stage solves again at FINE_SAMPLES (the cam transcription's grid). On
# ye2023: 720 samples (30 000 Jacobian entries, most of the KKT system) take
# 227 iterations and 9.9 s CPU; 180 take 164 and 4.2 s, p95 24.54 against
# 24.58 um (Monte Carlo, 2 000 builds).
PROFILE_SAMPLES = 180
COARSE_ROC_MARGIN = 1.02
COARSE_INNER_MARGIN = 1.0005  # nano-hummingbird's inner envelope dipped 3e-5 (relative) between 180 samples
FINE_SAMPLES = 720
CHECK_SAMPLES = 7200
# Weight of ((L - L_warm) / r1)^2 in the objective (units of 100 um): 1e-3 costs 0.1 um per r1 of string
# moved, so L has no flat direction and moves only where the p95 gains more.
L_REGULARISATION = 1e-3


@cache
def sensitivity_function(order: int) -> ca.Function:
    """(x, alpha, c, [r0, r3, d, L]) -> d theta / d q (1 x 5), q = (r0, r1, r3, d, L)
    of the roller's own part (r1: a uniform offset of the profile, c[0])."""
    x, a = ca.SX.sym("x", 3), ca.SX.sym("alpha")
    c, p = ca.SX.sym("c", 2 * order + 1), ca.SX.sym("p", 4)
    F = node_function("left", order)(x, a, c, p)[0]
    Jx = ca.jacobian(F, x)
    Jq = ca.horzcat(ca.jacobian(F, p[0]), ca.jacobian(F, c[0]), ca.jacobian(F, p[1]), ca.jacobian(F, p[2]),
                    ca.jacobian(F, p[3]))
    dx = -ca.solve(Jx, Jq)
    return ca.Function("dtheta_dq", [x, a, c, p], [dx[0, :]])


def backoff_k(target_yield: float) -> float:
    """k of every back-off: a build passes when both wings (two sides, two
    tails of a band) do, so each tail gets a quarter of the failure budget."""
    return NormalDist().inv_cdf(1.0 - (1.0 - target_yield) / 4.0)


def part_sigma(grad_left, grad_right, s, parts: str):
    """First-order sigma of a figure whose gradients w.r.t. the left part's
    and the right part's q = (r0, r1, r3, d, L) are given (CasADi rows)."""
    terms = []
    for j, name in enumerate(PARAMS):
        if parts == "shared" or name in SHARED:
            terms.append(((grad_left[j] + grad_right[j]) * s[j]) ** 2)
        else:
            terms += [(grad_left[j] * s[j]) ** 2, (grad_right[j] * s[j]) ** 2]
    return ca.sqrt(sum(terms) + 1e-16)


@dataclass
class CodesignNLP:
    opti: Opti
    geometry: dict  # name -> expression
    c: object
    X: object
    z: object  # nominal peak [um]
    sigma_peak: object  # [um]
    stroke: object  # vertex stroke [rad]
    sigma_stroke: object  # [rad]
    K: int
    N: int
    loaded: tuple = ()  # stroke.judged: loaded: the cam's loaded stroke at each point (codesign.loaded)
    offset: object = None  # the pair-sum centre: the best assembly (theta_R0 + theta_L0 - pi)


def build(problem: Problem, warm: Design, profile: FourierSupport, objective: str | None = None,
          nodes: int | None = None, samples: int | None = None, loaded: Problem | None = None) -> CodesignNLP:
    """The co-design NLP, warm-started at the sequential route (``warm``: its
    geometry, L its cam's best assembly; ``profile``: its cam). ``samples``:
    normal angles at which the profile's shape is held (default
    PROFILE_SAMPLES; ``profile_holds`` checks the answer on a fine grid).
    ``loaded``: the problem judged loaded (``problem`` its kinematic twin): its
    loaded band at every point held at the nominal parts (codesign.loaded)."""
    objective = objective or problem.robust.objective
    N, K = nodes or problem.robust.nodes, profile.order
    alpha = crank_grid(N)
    half = N // 2
    tol = problem.tolerances
    s = sigmas(tol)
    k_b = backoff_k(tol.target_yield)
    X0 = solve_taut(profile, alpha, "left", warm.r0, warm.r3, warm.d, warm.L)

    opti = Opti()
    b = problem.bounds
    r0 = opti.variable(init=warm.r0, scale=warm.r0, lower=b.r0.lower, upper=b.r0.upper)
    r3 = opti.variable(init=warm.r3, scale=max(warm.r3, 0.5), lower=b.r3.lower, upper=b.r3.upper)
    d = opti.variable(init=warm.d, scale=warm.d, lower=b.d.lower, upper=b.d.upper)
    L = opti.variable(init=warm.L, scale=warm.L, lower=b.L.lower, upper=b.L.upper)
    c0 = np.concatenate([np.asarray(profile.a, float), np.asarray(profile.b, float)[1:]])
    cscale = np.full(2 * K + 1, 0.05 * c0[0])
    cscale[0] = c0[0]
    c = opti.variable(init=c0, scale=cscale, n=2 * K + 1)
    r1 = c[0]
    Xs = [opti.variable(init=X0[i], scale=float(np.max(np.abs(X0[i]))), n=N) for i in range(3)]
    X = ca.horzcat(*Xs).T
    p = ca.vertcat(r0, r3, d, L)

    # --- closure at every node: both rollers (the right is node k + N/2) ---------
    rows = CamRows(opti, c, X, K)
    rows.closure(alpha.reshape(1, -1), p)


    # --- the profile: convex, smallest radius of curvature, inside the envelope ----
    roc = problem.manufacturing.min_radius_of_curvature
    n_phi = samples or max(16 * K, PROFILE_SAMPLES)
    phi = np.linspace(0, 2 * np.pi, n_phi, endpoint=False)
    margin = 1.001 if n_phi >= FINE_SAMPLES else COARSE_ROC_MARGIN  # room for the outline between the samples
    inner = 1.0 if n_phi >= FINE_SAMPLES else COARSE_INNER_MARGIN  # h dips between the samples too
    reach = d - r0 - r3 - CLEARANCE
    # wound at most cam.max_wrap_turns, clear of the axle (the cam NLP's own rows): L is chosen, not left at a bound
    rows.profile(phi, margin * roc, 0.5 * inner * r1, (0.995 * reach) ** 2,
                 2 * np.pi * problem.cam.max_wrap_turns, inner * axle_min(problem))

    # --- sensitivities of the nodes to every part's error (IFT) -------------------
    sens = sensitivity_function(K)
    k_max, k_min = int(np.argmax(X0[0])), int(np.argmin(X0[0]))
    pair0 = X0[0][:half] + X0[0][half:]
    i_hi, i_lo = int(np.argmax(pair0)), int(np.argmin(pair0))

    def g(i):
        return sens(X[:, i % N], float(alpha[i % N]), c, p)

    d_stroke = g(k_max) - g(k_min)
    sigma_stroke = part_sigma(d_stroke, 0 * d_stroke, s, "independent")  # one wing: its own part, and the bearing
    def arm_at(i):  # the lever arm at node i, off the mapped closure (whose rows are differentiated by pair)
        return node_function("left", K)(X[:, i], float(alpha[i]), c, p)[1]

    w_mid = 0.5 * (arm_at(i_hi) + arm_at(i_lo))
    # the peak is w (S_hi - S_lo) / 2 about the best centre: half of w times the range's sigma
    sigma_peak = 0.5e3 * w_mid * part_sigma(g(i_hi) - g(i_lo), g(i_hi + half) - g(i_lo + half), s, tol.parts)

    # --- each wing's stroke in the band, backed off ----------------------------------
    # The nodes' parabolas miss the simulator's stroke by O(h^2): what they
    # miss at the warm start is added back (defect correction, as cam.transcription).
    judged_stroke = simulate_cam(profile, warm, 720).stroke_left
    defect = judged_stroke - (vertex(X0[0], k_max) - vertex(X0[0], k_min))
    window_defect = judged_stroke - (X0[0].max() - X0[0].min())
    stroke = rows.stroke(k_max, k_min) + defect
    target, band = required_stroke(problem)
    lo_v = opti.variable(init=X0[0].min(), scale=abs(X0[0].min()) + 1.0)
    hi_v = opti.variable(init=X0[0].max(), scale=abs(X0[0].max()) + 1.0)
    rows.stroke_window(lo_v, hi_v)

    # --- every judged sizing rule (and the stroke band), backed off by k sigma ------
    # the one margins builder (design.margins) on symbols: the side's q and its stroke
    qs = ca.SX.sym("q", 5)
    ss = ca.SX.sym("stroke_deg")
    names, m = margins(problem, None, dict(zip(PARAMS, ca.vertsplit(qs))), lambda: ss)
    built = {c.name for c in judged(problem)}
    scale = {c.name: c.scale for c in constraints_for(problem)}
    M = ca.Function("margins", [qs, ss], [m, ca.jacobian(m, qs), ca.jacobian(m, ss)])
    q = ca.vertcat(r0, r1, r3, d, L)
    mv, dmq, dms = M(q, DEG * stroke)
    dm = dmq + dms @ (DEG * d_stroke)  # total derivative w.r.t. the side's q (via the stroke too)
    for i, name in enumerate(names):
        if name == "string_reaches":  # the circle's reach: the closure at every node holds the cam's
            continue
        if name not in built:
            opti.constrain(name, mv[i], lower=0.0, scale=scale[name])
        else:
            sig = part_sigma(dm[i, :], 0 * dm[i, :], s, "independent")
            opti.constrain(name + "_backed_off", mv[i] - k_b * sig, lower=0.0, scale=scale[name])
    if band is not None:
        opti.constrain("stroke_window", target + band - k_b * DEG * sigma_stroke - DEG * (hi_v - lo_v + window_defect),
                       lower=0.0, scale=1.0)

    # --- objective: p95 (or nominal) of the peak stuck/slack -------------------------
    offset = opti.variable(init=0.5 * (pair0.max() + pair0.min()), scale=abs(pair0.mean()) + 1.0)
    err = rows.pair_error(offset)
    z = opti.variable(init=float(np.max(np.abs(1e3 * warm.r1 * (pair0 - 0.5 * (pair0.max() + pair0.min()))))),
                      scale=100.0, lower=0.0)
    rows.epigraph(z, err)
    rows.by_pairs(offset, z)
    pts = () if loaded is None else hold_loaded_band(loaded, opti, c, p, K, warm, profile, offset)
    smooth = rows.smoothness()
    how = problem.tolerances.assembly
    swing = 1e3 * w_mid * np.radians(how.precision_deg) if how.precision_deg > 0 else 0  # phase error's lever
    peak95 = assembly.p95(z, sigma_peak, swing) if objective == "p95" else z
    # L: the nominal peak repeats with every turn of string, so L is held near the warm start's (the
    # sequential cam's best assembly) by L_REGULARISATION; the p95 moves it only as far as it pays, within the wrap
    reg = L_REGULARISATION * ((L - warm.L) / warm.r1) ** 2
    opti.minimize(peak95 / 100.0 + problem.cam.smoothing * smooth / (r1**2) + reg)
    geometry = {"r0": r0, "r1": r1, "r3": r3, "d": d, "L": L}
    return CodesignNLP(opti, geometry, c, X, z, sigma_peak, stroke, sigma_stroke, K, N, pts, offset)


def profile_holds(problem: Problem, profile: FourierSupport, design: Design) -> bool:
    """The profile's shape on a fine grid (CHECK_SAMPLES normal angles): convex
    with the smallest radius of curvature, inside the envelope (as the NLP holds it)."""
    K = profile.order
    phi = np.linspace(0, 2 * np.pi, CHECK_SAMPLES, endpoint=False)
    c = np.concatenate([np.asarray(profile.a, float), np.asarray(profile.b, float)[1:]])
    h, dh, h2 = basis(K, phi) @ c, basis(K, phi, 1) @ c, basis(K, phi, 2) @ c
    reach = design.d - design.r0 - design.r3 - CLEARANCE
    return bool(np.all(h + h2 >= problem.manufacturing.min_radius_of_curvature) and np.all(h >= 0.5 * c[0])
                and np.all(h**2 + dh**2 <= reach**2) and np.all(h >= axle_min(problem) - 1e-9))
