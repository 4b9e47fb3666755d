"""The loaded stroke inside the design NLP (stroke.judged: loaded, issue 23).

At each operating point (loads.params.operating_points) the periodic state of
loads/periodic.py is written on the design's variables at LOADED_NODES crank
nodes (design_term.periodic_on_design). The wing's angle beta between the
nodes is the trigonometric interpolant of its node values, and two unknown
crank angles per point are held at its maximum and minimum (dbeta/dalpha = 0,
the curvature's sign), as the kinematic stroke's turning points are. So the
loaded stroke, and each loaded half-stroke about the kinematic centre of the
stroke, are smooth functions of the design. The crank frequency is the
collocation's own (1 / the period), the string-wing modes those of
loads.model.string_wing_modes with the circle's lever arm 2 r1, one loop taut
and both (with a compliant phase keeper, K_keeper, four modes). With a
compliant keeper beta (X[0]) is the left wing's angle. The loads stage judges every optimum at its own nodes
by solve_ivp (design/loaded.py)."""

import casadi as ca
import numpy as np

from ..model.kinematics import crank_grid
from ..solvers.collocation import stationary_extremes
from .design_term import periodic_on_design
from .model import OUTPUTS
from .params import operating_points

LOADED_NODES = 40  # the audit: 40 nodes within 0.1 deg of 720 for the loaded stroke
LOADED_INSET_DEG = 0.15  # NLP bands held this far inside: 40 nodes vs the judge (0.11 at Table 2, 0.013 at the optimum)
DEG = 180.0 / np.pi


def inset_deg(problem, sense: str) -> float:
    """How far inside its bound an NLP holds a loaded row in degrees: LOADED_INSET_DEG,
    at most half the band (``sense`` "in") so a narrow band keeps room."""
    band = problem.stroke.tolerance_deg if sense == "in" else None
    return LOADED_INSET_DEG if band is None else min(LOADED_INSET_DEG, 0.5 * band)


def trig_weights(N: int) -> np.ndarray:
    """N x N: the trigonometric interpolant's coefficients [a0, a1, b1, ...,
    a_{N/2}] from N node values on crank_grid(N) (N even; the Nyquist term cosine only)."""
    alpha = crank_grid(N)
    rows = [np.full(N, 1.0 / N)]
    for k in range(1, N // 2):
        rows += [2.0 / N * np.cos(k * alpha), 2.0 / N * np.sin(k * alpha)]
    rows.append(np.cos(N // 2 * alpha) / N)
    return np.vstack(rows)


def trig_function(N: int) -> ca.Function:
    """(a, node values) -> (g, dg/da, d2g/da2) of the trigonometric interpolant."""
    a, y = ca.MX.sym("a"), ca.MX.sym("y", N)
    c = ca.mtimes(ca.DM(trig_weights(N)), y)
    g = c[0]
    for k in range(1, N // 2):
        g = g + c[2 * k - 1] * ca.cos(k * a) + c[2 * k] * ca.sin(k * a)
    g = g + c[N - 1] * ca.cos(N // 2 * a)
    dg = ca.jacobian(g, a)
    return ca.Function("trig", [a, y], [g, dg, ca.jacobian(dg, a)])


def trig_values(y, a) -> np.ndarray:
    """The interpolant of node values ``y`` at numeric angles ``a``."""
    y = np.asarray(y, float)
    N = y.size
    c = trig_weights(N) @ y
    a = np.atleast_1d(np.asarray(a, float))
    g = np.full(a.size, c[0])
    for k in range(1, N // 2):
        g += c[2 * k - 1] * np.cos(k * a) + c[2 * k] * np.sin(k * a)
    return g + c[N - 1] * np.cos(N // 2 * a)


def loaded_quantities(t, centre, nodes: int = LOADED_NODES, **roller) -> tuple:
    """One dict per operating point, CasADi on the design's variables: name,
    stroke [deg], upper and lower half-stroke about ``centre`` (beta's kinematic
    mid-stroke [rad]) [deg], crank frequency [Hz], stiffness k [N/mm] and wing
    inertia I_w (for the modes). ``roller``: periodic_on_design's jets and
    start (default the design's circle; the co-design's cam, codesign/loaded.py)."""
    out, starts = [], []
    fine = np.linspace(0.0, 2 * np.pi, 720, endpoint=False)
    fn = trig_function(nodes)
    for i, (name, m) in enumerate(operating_points(t.problem)):
        X, o, start = periodic_on_design(t, m, nodes, name=f"loaded_collocation_{i}", **roller)
        starts.append(start)

        def turning(s, start=start, which=0):
            g = trig_values(start(s)[0][0], fine)
            return float(fine[int(np.argmax(g) if which == 0 else np.argmin(g))])

        a_max = t.variable(lambda s, f=turning: f(s, which=0), 1.0)
        a_min = t.variable(lambda s, f=turning: f(s, which=1), 1.0)
        hi, lo = stationary_extremes(t, f"loaded_turning_{i}", fn, a_max, a_min, ca.vec(X[0, :]))
        period = ca.sum2(o[OUTPUTS.index("dt_dalpha"), :]) * (2 * np.pi / nodes)
        out.append({"name": name, "stroke": DEG * (hi - lo), "upper": DEG * (hi - centre),
                    "lower": DEG * (centre - lo), "frequency": 1.0 / period, "k": m.k, "I_wing": m.I_wing,
                    "K_keeper": m.keeper_stiffness})

    def start_near(s):
        """The start on the article's rules (kinematic stroke at the target), then
        r0 scaled by target / its mean loaded stroke there (the stroke grows as
        r0 / r1) and moved onto the sizing rules: IPOPT begins near the loaded band."""
        near = t.feasible_near(s)
        loaded = np.mean([DEG * np.ptp(trig_values(st(near)[0][0], fine)) for st in starts])
        return t.feasible_near({**near, "r0": near["r0"] * t.problem.stroke.target_deg / loaded}, view="sizing")

    t.start_near = start_near
    return tuple(out)
