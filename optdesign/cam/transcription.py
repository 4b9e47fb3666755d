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
The NLP (Transcription) is made once per shape, its numbers parameters, and
solved for each design (Transcription.set, then synthesise's solve).
"""

from dataclasses import dataclass, replace
from functools import lru_cache

import casadi as ca
import numpy as np

from ..geometry.support import FourierSupport
from ..limits import FEWEST_NODES
from ..model import JUDGE_POINTS, Design, simulate
from ..model.kinematics import crank_grid
from ..precision import ANGLE_TIE
from ..problem.schema import ROUNDNESS
from ..solvers import DERIVATIVES, Opti
from .rows import CamRows, basis, vertex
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
    roundness: float = ROUNDNESS  # weight pulling the untouched part of the profile to the circle
    axle_min: float = 0.0  # the profile's least distance from the axis: max(axle radius + wall, r1_min) [mm]
    max_wrap: float = 2 * np.pi  # each strand's wrap from its anchor E, at most this [rad] (cam.max_wrap_turns)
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


def synthesise(design: Design, spec: CamSpec, max_iter=500) -> CamSolution:
    N, K = spec.nodes, spec.harmonics
    if N % 2 or N < FEWEST_NODES:  # cam_spec refuses such a count as input (limits.CAM_NODES); this guards the API
        raise ValueError(f"nodes must be even and >= {FEWEST_NODES}, got {N}")
    base = design.with_(r3=0.0 if spec.point_bearing else design.r3)
    alpha = crank_grid(N)
    X0 = circle_nodes(base, alpha)
    circle = simulate(base, JUDGE_POINTS)
    stroke = circle.stroke_left if spec.stroke is None else spec.stroke
    # The nodes are numbered from the circle's top turning node, so that the
    # NLP's shape (and its costly derivatives: Transcription) is the same for
    # every design whose bottom turning node lies as far on (half a turn, as a rule).
    top = int(np.argmax(X0[0]))
    turn = np.roll(np.arange(N), -top)  # NLP node j is crank node turn[j]
    alpha, X0 = alpha[turn], X0[:, turn]
    if spec.waveform is not None and np.size(spec.waveform) != N:
        raise ValueError(f"the waveform has {np.size(spec.waveform)} values for {N} nodes")
    bottom = int(np.argmin(X0[0])) if spec.waveform is None else None
    nlp = _transcription(N, K, bottom)
    nlp.set(design=base, spec=spec, alpha=alpha, X0=X0, circle=circle, stroke=stroke,
            waveform=None if spec.waveform is None else np.asarray(spec.waveform, float)[turn])

    # Every node depends on every coefficient: the whole Lagrangian's Hessian is
    # slow to build (3.3 CPU-s at 360 nodes); its derivatives are taken by node
    # pair (CamRows.by_pairs: 0.55 CPU-s, the same numbers), the rest made SX.
    sol = nlp.opti.run(max_iter=max_iter, tol=spec.tolerance, expand=DERIVATIVES)
    cv = np.asarray(sol.value(nlp.c), dtype=float).ravel()
    profile = FourierSupport(cv[: K + 1], np.concatenate([[0.0], cv[K + 1 :]]))
    Xv = np.empty((3, N))
    Xv[:, turn] = np.asarray(sol.value(nlp.X), dtype=float).reshape(3, N)  # back to crank order
    return CamSolution(
        profile=profile, success=sol.success, exit_status=sol.exit_status,
        iterations=sol.iterations, time_s=sol.time_s, theta=Xv[0], contact=Xv[1] - Xv[0],
        peak_nlp_um=float(sol.value(nlp.z)), retreat_nodes=retreat_nodes(Xv), design=base,
        violations=tuple(_in_crank_order(v, turn) for v in sol.violations),
    )


# The constraints with a row per node (closure: three), whose broken element
# a failure names: numbered by crank node, not by the NLP's own order.
PER_NODE = {"closure": 3, "stroke_window_lo": 1, "stroke_window_hi": 1, "peak_epigraph_hi": 1, "peak_epigraph_lo": 1}


def _in_crank_order(v, turn):
    rows = PER_NODE.get(v.name)
    if rows is None or v.at is None:
        return v
    return replace(v, at=rows * int(turn[v.at // rows]) + v.at % rows)


@lru_cache(maxsize=3)  # a 360-node, 6-harmonic NLP holds about 190 MB
def _transcription(N: int, K: int, bottom: int | None) -> "Transcription":
    """The NLP of one shape (nodes, harmonics, where the bottom turning node
    lies; None: a waveform to track), made once per process: every number of
    a design and its spec is a parameter, so a second cam of this shape reuses
    the NLP, its derivatives and its solver."""
    return Transcription(N, K, bottom)


class Transcription:
    """The cam NLP, read top to bottom; ``set`` gives it a design, a spec and a start."""

    def __init__(self, N: int, K: int, bottom: int | None):
        self.N, self.K, self.bottom = N, K, bottom
        opti = self.opti = Opti()
        par = self.par = {}

        def parameter(name, n=1, m=1):
            par[name] = opti.parameter(n, m)
            return par[name]

        # --- the profile: h = a0 + sum a_k cos k phi + b_k sin k phi ----------------
        self.cs = opti.variable(init=np.zeros(2 * K + 1), scale=1.0, n=2 * K + 1)
        c = self.c = parameter("c_scale", 2 * K + 1) * self.cs

        # --- the nodes: X = [theta; psi_e; psi_c] at every crank angle --------------
        self.Xs = [opti.variable(init=np.zeros(N), scale=1.0, n=N) for _ in range(3)]
        X_scale = parameter("X_scale", 3)
        X = self.X = ca.horzcat(*(X_scale[i] * self.Xs[i] for i in range(3))).T  # 3 x N

        # --- close the loop at every node -----------------------------------------
        rows = self.rows = CamRows(opti, c, X, K)
        rows.closure(parameter("alpha", 1, N), parameter("geometry", 4))

        # --- manufacturable: convex, min radius of curvature, inside the envelope ---
        phi = self.phi = np.linspace(0, 2 * np.pi, max(32 * K, 720), endpoint=False)
        rows.profile(phi, parameter("min_curvature_radius"), parameter("min_radius"),
                     parameter("max_radius_squared"), parameter("max_wrap"), parameter("axle_min"))
        H0 = basis(K, phi)

        # --- objective ----------------------------------------------------------------
        self.z = opti.variable(init=0.0, scale=100.0, lower=0.0)
        self.scaled = {}  # name -> its unit-scale variable (times the parameter NAME_scale)

        def variable(name):
            self.scaled[name] = opti.variable(init=0.0, scale=1.0)
            return parameter(f"{name}_scale") * self.scaled[name]

        r1 = parameter("r1")
        if bottom is not None:
            # The nodes miss the true turning points by O(h^2): the stroke is taken
            # at the vertices of the parabolas through the turning nodes and their
            # neighbours, as the forward simulator refines its own extremes (the
            # bounds add back what the parabolas still miss on the circle).
            opti.constrain("stroke_at_turning_nodes", rows.stroke(0, bottom),
                           lower=parameter("stroke_lo"), upper=parameter("stroke_hi"), scale=0.1)
            lo, hi = variable("lo"), variable("hi")
            rows.stroke_window(lo, hi)
            opti.constrain("stroke_window", hi - lo, upper=parameter("stroke_window"), scale=0.1)
            offset = variable("offset")
            rows.epigraph(self.z, rows.pair_error(offset))
            rows.by_pairs(offset, self.z)  # derivatives by node pair: 0.1 s to build instead of 4
        else:
            rows.epigraph(self.z, 1e3 * 2 * r1 * (rows.theta - (variable("th0") - parameter("waveform", 1, N))))
            rows.by_nodes()
        smooth = rows.smoothness()
        # Where no string ever lies (weight 1, mean over those angles), only convexity matters: keep the roller there.
        off_circle = ca.dot(parameter("untouched", phi.size), (ca.mtimes(H0, c) - r1) ** 2)
        opti.minimize(self.z / 100.0 + (parameter("smoothing") * smooth + parameter("roundness") * off_circle) / r1**2)

    def set(self, design: Design, spec: CamSpec, alpha, X0, circle, stroke, waveform=None) -> None:
        """The numbers of one cam (``alpha``, ``X0``: in the NLP's node order), and the start: the circle."""
        K, opti, r1 = self.K, self.opti, design.r1
        c0 = np.zeros(2 * K + 1)
        c0[0] = r1
        c_scale = np.full(2 * K + 1, 0.05 * r1)
        c_scale[0] = r1
        X_scale = np.max(np.abs(X0), axis=1)
        free = untouched(X0, self.phi)
        values = {"c_scale": c_scale, "X_scale": X_scale, "alpha": alpha.reshape(1, -1),
                  "geometry": [design.r0, design.r3, design.d, design.L], "r1": r1,
                  "min_curvature_radius": 1.001 * spec.min_radius_of_curvature,  # room between the sampled angles
                  "min_radius": spec.min_radius,
                  # held at sampled normal angles; the 0.5% margin covers the outline between them
                  "max_radius_squared": (0.995 * spec.max_radius) ** 2,
                  "smoothing": spec.smoothing, "roundness": spec.roundness,
                  "max_wrap": spec.max_wrap, "axle_min": spec.axle_min,
                  "untouched": free / max(int(free.sum()), 1)}
        starts = {}
        if waveform is None:
            tol = min(STROKE_MARGIN * spec.stroke_tolerance, STROKE_HOLD)
            target = stroke - (circle.stroke_left - (vertex(X0[0], 0) - vertex(X0[0], self.bottom)))
            S0 = X0[0][: self.N // 2] + X0[0][self.N // 2 :]
            values.update(stroke_lo=target - tol, stroke_hi=target + tol, stroke_window=target + tol)
            starts.update(lo=(X0[0].min(), abs(X0[0].min()) + 1.0), hi=(X0[0].max(), abs(X0[0].max()) + 1.0),
                          offset=(0.5 * (S0.max() + S0.min()), abs(S0.mean()) + 1.0))
        else:
            values["waveform"] = waveform.reshape(1, -1)
            starts["th0"] = (float(np.mean(X0[0] + waveform)), abs(X0[0].mean()) + 1.0)
        for name, (start, scale) in starts.items():
            values[f"{name}_scale"] = scale
            opti.start_at(self.scaled[name], start / scale)
        for name, value in values.items():
            opti.set_value(self.par[name], value)
        opti.start_at(self.cs, c0 / c_scale)
        for i in range(3):
            opti.start_at(self.Xs[i], X0[i] / X_scale[i])
        opti.start_at(self.z, 1e3 * circle.stuck_slack_peak)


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
    point retreat"), both by more than precision.ANGLE_TIE: a node where the
    roller or the contact stands still is not a retreat by noise."""
    theta, contact = X[0], X[1] - X[0]
    dth = np.roll(theta, -1) - np.roll(theta, 1)
    dct = np.roll(contact, -1) - np.roll(contact, 1)
    return [int(i) for i in np.flatnonzero((np.abs(dth) > ANGLE_TIE) & (np.sign(dth) * dct > ANGLE_TIE))]


__all__ = ["CamSpec", "CamSolution", "synthesise"]
