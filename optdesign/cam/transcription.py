"""The cam profile as ONE NLP (direct transcription), read top to bottom.

Unknowns: the profile's support function (a Fourier series of order K) and,
at each of N crank nodes over a full turn, the left roller's angle theta and
the normal angles psi_e, psi_c of its two strands: X = opti.variable(3, N).
Constraints: exact closure at every node (two tangencies with the bearing's
true radius, and the string length); convexity with a minimum radius of
curvature (linear in the coefficients); the roller's envelope; the stroke.
Objective: the peak stuck/slack over the turn (epigraph), plus a small
smoothness term. The right roller is the point-symmetric copy, so its angle
at node k is the left's at node k + N/2 (plus pi). Warm start: the circle.
"""

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..geometry.support import FourierSupport
from ..model import JUDGE_POINTS, Design, simulate
from ..model.kinematics import crank_grid
from ..solvers import DERIVATIVES, Opti
from .closure import node_function
from .simulate import circle_start

STROKE_MARGIN = 0.9  # of cam.stroke_tolerance_deg: room for what the parabolas leave
# The cam keeps the design's stroke centre (issue 13 item 6): a robust design
# centred its stroke in the band, and a cam that drifts within
# cam.stroke_tolerance_deg would spend that margin. The NLP holds the
# design's stroke to within this; the judge still checks stroke_tolerance.
STROKE_HOLD = np.radians(0.02)


@dataclass(frozen=True)
class CamSpec:
    """What the cam must satisfy (lengths in mm, angles in rad)."""

    nodes: int = 360
    harmonics: int = 6  # K; 8 and 24 lower ye2023's peak by about 1.5% and 4%, at 1.6x and 6x the time
    min_radius_of_curvature: float = 0.3
    min_radius: float = 0.6  # the profile contains this disc (hub)
    max_radius: float = 1.8  # the profile lies inside this disc (envelope)
    stroke: float | None = None  # target stroke; None: the circle's
    stroke_tolerance: float = np.radians(0.5)
    smoothing: float = 1e-3  # weight of sum k^4 (a_k^2 + b_k^2), relative to the peak in um
    point_bearing: bool = False  # r3 = 0 (the article's simplification)
    waveform: np.ndarray | None = None  # left flapping angle at the nodes [rad]: track it instead
    roundness: float = 0.0  # weight pulling the untouched part of the profile to the circle
    tolerance: float = 1e-6  # IPOPT's, on an objective in units of 100 um: finer adds iterations, not microns


@dataclass
class CamSolution:
    profile: FourierSupport
    success: bool
    exit_status: str
    iterations: int
    time_s: float
    theta: np.ndarray  # left roller's angle at the nodes
    contact: np.ndarray  # roller-frame normal angle of the external strand's contact
    peak_nlp_um: float  # the NLP's own peak (the simulator's figure is the one to trust)
    retreat_nodes: list
    design: Design
    violations: tuple = ()  # a failed solve's broken named constraints, worst first


def circle_nodes(design: Design, alpha):
    """The left circular roller's [theta; psi_e; psi_c]: the NLP's warm start."""
    return circle_start(alpha, "left", design.r1, design.r0, design.r3, design.d, design.L)


def basis(order: int, phi, derivative: int = 0) -> np.ndarray:
    """Rows: the linear map from coeffs [a0..aK, b1..bK] to h^(derivative)(phi)."""
    k = np.arange(1, order + 1)
    kp = np.outer(phi, k)
    dcos = [np.cos, lambda t: -np.sin(t), lambda t: -np.cos(t)][derivative]
    dsin = [np.sin, np.cos, lambda t: -np.sin(t)][derivative]
    scale = k.astype(float) ** derivative
    const = np.ones((phi.size, 1)) if derivative == 0 else np.zeros((phi.size, 1))
    return np.hstack([const, dcos(kp) * scale, dsin(kp) * scale])


def synthesise(design: Design, spec: CamSpec, max_iter=500) -> CamSolution:
    N, K = spec.nodes, spec.harmonics
    if N % 2 or N < 16:
        raise ValueError(f"nodes must be even and >= 16, got {N}")
    r0, r1, d, L = design.r0, design.r1, design.d, design.L
    r3 = 0.0 if spec.point_bearing else design.r3
    base = design.with_(r3=r3)
    alpha = crank_grid(N)
    X0 = circle_nodes(base, alpha)
    circle = simulate(base, JUDGE_POINTS)
    stroke = circle.stroke_left if spec.stroke is None else spec.stroke

    opti = Opti()
    # --- the profile: h = a0 + sum a_k cos k phi + b_k sin k phi ----------------
    c0 = np.zeros(2 * K + 1)
    c0[0] = r1
    scale = np.full(2 * K + 1, 0.05 * r1)
    scale[0] = r1
    c = opti.variable(init=c0, scale=scale, n=2 * K + 1)

    # --- the nodes: X = [theta; psi_e; psi_c] at every crank angle --------------
    Xs = [opti.variable(init=X0[i], scale=float(np.max(np.abs(X0[i]))), n=N) for i in range(3)]
    X = ca.horzcat(*Xs).T  # 3 x N
    theta = X[0, :]

    # --- close the loop at every node -----------------------------------------
    F, arm = node_function("left", K).map(N)(X, alpha.reshape(1, -1), c, [r0, r3, d, L])
    opti.constrain("closure", ca.vec(F), lower=0.0, upper=0.0, scale=0.01)

    # --- manufacturable: convex, min radius of curvature, inside the envelope ---
    phi = np.linspace(0, 2 * np.pi, max(32 * K, 720), endpoint=False)
    H0, H2 = basis(K, phi), basis(K, phi, 2)
    # 1.001: room for the outline between the sampled angles
    opti.constrain("radius_of_curvature", ca.mtimes(H0 + H2, c), lower=1.001 * spec.min_radius_of_curvature, scale=0.1)
    h = ca.mtimes(H0, c)
    opti.constrain("envelope_inner", h, lower=spec.min_radius, scale=0.1)
    dh = ca.mtimes(basis(K, phi, 1), c)
    # held at sampled normal angles; the 0.5% margin covers the outline between them
    opti.constrain("envelope_outer", h**2 + dh**2, upper=(0.995 * spec.max_radius) ** 2, scale=0.1)

    # --- objective ----------------------------------------------------------------
    half = N // 2
    z = opti.variable(init=1e3 * circle.stuck_slack_peak, scale=100.0, lower=0.0)
    if spec.waveform is None:
        k_max = int(np.argmax(X0[0]))
        k_min = int(np.argmin(X0[0]))
        tol = min(STROKE_MARGIN * spec.stroke_tolerance, STROKE_HOLD)
        # The nodes miss the true turning points by O(h^2): the stroke is taken
        # at the vertices of the parabolas through the turning nodes and their
        # neighbours, as the forward simulator refines its own extremes; what
        # the parabolas still miss on the circle is added back (defect correction).
        stroke = stroke - (circle.stroke_left - (vertex(X0[0], k_max) - vertex(X0[0], k_min)))
        opti.constrain("stroke_at_turning_nodes", vertex(theta, k_max) - vertex(theta, k_min),
                       lower=stroke - tol, upper=stroke + tol, scale=0.1)
        lo = opti.variable(init=X0[0].min(), scale=abs(X0[0].min()) + 1.0)
        hi = opti.variable(init=X0[0].max(), scale=abs(X0[0].max()) + 1.0)
        opti.constrain("stroke_window_lo", (theta - lo).T, lower=0.0, scale=0.1)
        opti.constrain("stroke_window_hi", (hi - theta).T, lower=0.0, scale=0.1)
        opti.constrain("stroke_window", hi - lo, upper=stroke + tol, scale=0.1)
        pair = theta[:half] + theta[half:]  # S = theta(a) + theta(a - pi)
        w = 0.5 * (arm[:half] + arm[half:])
        S0 = X0[0][:half] + X0[0][half:]
        offset = opti.variable(init=0.5 * (S0.max() + S0.min()), scale=abs(S0.mean()) + 1.0)
        err = 1e3 * w * (pair - offset)  # string length [um]
    else:
        th0 = opti.variable(init=float(np.mean(X0[0] + spec.waveform)), scale=abs(X0[0].mean()) + 1.0)
        err = 1e3 * 2 * r1 * (theta - (th0 - spec.waveform.reshape(1, -1)))
    opti.constrain("peak_epigraph_hi", (z - err).T, lower=0.0, scale=10.0)
    opti.constrain("peak_epigraph_lo", (z + err).T, lower=0.0, scale=10.0)
    k = np.arange(1, K + 1) ** 2 / K**2
    smooth = ca.sumsqr(np.concatenate([k, k]) * c[1:])
    # Where no string ever lies, only convexity matters: keep the roller there.
    free = untouched(X0, phi)
    off_circle = ca.sumsqr(ca.mtimes(H0[free], c) - r1) / max(int(free.sum()), 1)
    opti.minimize(z / 100.0 + spec.smoothing * smooth / r1**2 + spec.roundness * off_circle / r1**2)

    # Every node depends on every coefficient: the SX Hessian of the whole graph
    # is slow to build (6.5 s of ye2023's 9.7 s at 360 nodes) and the MX graph's
    # derivatives slow to evaluate (9.6 s of 13.5 s); derivatives taken on the
    # MX graph, then made SX, cost 5 s to build and 1 s to evaluate.
    sol = opti.run(max_iter=max_iter, tol=spec.tolerance, expand=DERIVATIVES)
    cv = np.asarray(sol.value(c), dtype=float).ravel()
    profile = FourierSupport(cv[: K + 1], np.concatenate([[0.0], cv[K + 1 :]]))
    Xv = np.asarray(sol.value(X), dtype=float).reshape(3, N)
    return CamSolution(
        profile=profile, success=sol.success, exit_status=sol.exit_status,
        iterations=sol.iterations, time_s=sol.time_s, theta=Xv[0], contact=Xv[1] - Xv[0],
        peak_nlp_um=float(sol.value(z)), retreat_nodes=retreat_nodes(Xv), design=base,
        violations=tuple(sol.violations),
    )


def vertex(theta, k):
    """Extreme of the parabola through nodes k - 1, k, k + 1 of a periodic row."""
    n = theta.numel() if hasattr(theta, "numel") else len(theta)
    ym, y0, yp = theta[(k - 1) % n], theta[k], theta[(k + 1) % n]
    return y0 - (ym - yp) ** 2 / (8 * (ym - 2 * y0 + yp))


def untouched(X0, phi, margin=np.pi / 6) -> np.ndarray:
    """Normal angles (roller frame) that neither strand touches nor the wound
    string covers, on the circle's run, with a margin: contacts span
    [min(phi_e, phi_c), 0] (E is at 0)."""
    contact = np.concatenate([X0[1] - X0[0], X0[2] - X0[0]])
    lo = contact.min() - margin
    wrapped = (phi - 2 * np.pi) if lo < 0 else phi
    return ~((wrapped >= lo) & (wrapped <= margin))


def retreat_nodes(X) -> list:
    """Nodes where the contact runs backwards along the profile: it moves
    with the roller's turn instead of against it (the article's "tangent
    point retreat")."""
    theta, contact = X[0], X[1] - X[0]
    dth = np.roll(theta, -1) - np.roll(theta, 1)
    dct = np.roll(contact, -1) - np.roll(contact, 1)
    return [int(i) for i in np.flatnonzero(dth * dct > 0)]


__all__ = ["CamSpec", "CamSolution", "synthesise"]
