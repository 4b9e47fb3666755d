"""The loaded stroke inside the co-design NLP (stroke.judged: loaded, issue 23).

The design search's loaded rows (loads/loaded_term.py: the periodic
collocation at each loads.points entry, the trigonometric interpolant and its
turning points) written on the co-design's unknowns: the roller is the cam
the NLP shapes, its jet a CasADi function of the Fourier coefficients and
the geometry (loads/cam_term.py) at the collocation's nodes and midpoints,
where the left roller's taut states are unknowns held by their own closure
rows (loaded_closure). The assembly is the NLP's own pair-sum centre. The
band (constraints.loaded_constraints' loaded_stroke, held LOADED_INSET_DEG
inside as the design NLP holds it) is held at the nominal parts, one named
row per point; the stage judges the answer by the loads stage (solve_ivp)."""

from types import SimpleNamespace

import casadi as ca
import numpy as np

from ..cam.closure import coefficients, node_function
from ..cam.rows import CLOSURE_SCALE
from ..design.constraints import loaded_constraints
from ..loads.cam_term import SIDE_ROWS, cam_jet_rows, jet_block_rows, left_jet_function, taut_start
from ..loads.loaded_term import inset_deg, loaded_quantities
from ..loads.periodic import robust_collocation, warm_start
from ..loads.rollers import CamRoller

START = {}  # the co-design has one start, the sequential route's cam: every initial guess is taken there


class CamTerms:
    """What loaded_quantities writes on (design.nlp.Terms' part of it): the
    co-design's Opti, its coefficients ``c`` and geometry ``p`` = [r0, r3, d,
    L], the warm cam (``profile``, ``warm`` with its L) and the pair-sum
    centre ``offset`` (theta_R0 + theta_L0 - pi, the best assembly)."""

    def __init__(self, problem, opti, c, p, order, warm, profile, offset):
        self.problem, self._opti, self.c, self.p, self.K = problem, opti, c, p, order
        self.warm, self.profile, self.offset = warm, profile, offset
        self.roller = CamRoller(profile, warm, warm.L)  # the loads stage's cam at the start
        self.opti = SimpleNamespace(prefer=lambda **ipopt: None)  # the co-design keeps its own IPOPT options
        self._jets = {}

    def variable(self, guess, scale, lower=None, upper=None, n=1):
        return self._opti.variable(init=guess(START), scale=scale, lower=lower, upper=upper, n=n)

    def constrain(self, name, expr, lower=-np.inf, upper=np.inf, scale=1.0):
        self._opti.constrain(name, expr, lower=lower, upper=upper, scale=scale)

    @staticmethod
    def feasible_near(start, view="kinematic"):
        return start


def cam_jets(t: CamTerms, N: int):
    """The cam's jets at the N nodes and midpoints (periodic_on_design's ``jets``):
    the left roller's taut states and its jet there and at each + pi are
    unknowns, held by the closure (loaded_closure) and by the jet's definition
    (loaded_jet), their derivatives by angle (Opti.block); made once per NLP and
    node count (every point shares them)."""
    if N not in t._jets:
        opti, K = t._opti, t.K
        angles, Y0 = taut_start(t.profile, t.warm, N)
        M, row = angles.size, ca.DM(angles).T
        w = t.warm
        J0 = np.asarray(left_jet_function(K).map(M)(Y0, row, coefficients(t.profile), [w.r0, w.r3, w.d, w.L]))
        Y = ca.horzcat(*[opti.variable(init=Y0[i], scale=max(float(np.max(np.abs(Y0[i]))), 1.0), n=M)
                         for i in range(3)]).T
        J = ca.horzcat(*[opti.variable(init=J0[i], scale=max(float(np.max(np.abs(J0[i]))), 1e-3), n=M)
                         for i in range(SIDE_ROWS)]).T
        F = node_function("left", K).map(M)(Y, row, t.c, t.p)[0]
        closure_at = opti.rows
        t.constrain("loaded_closure", ca.vec(F), lower=0.0, upper=0.0, scale=CLOSURE_SCALE)
        jet = left_jet_function(K).map(M)(Y, row, t.c, t.p)
        jet_at = opti.rows
        t.constrain("loaded_jet", ca.vec(J - jet), lower=0.0, upper=0.0)
        k = np.arange(M)
        at = np.vstack([closure_at + 3 * k + np.arange(3)[:, None], jet_at + SIDE_ROWS * k + np.arange(SIDE_ROWS)[:, None]])
        opti.block(jet_block_rows(K), ca.vertcat(Y, J, ca.repmat(ca.vertcat(t.c, t.p), 1, M)), row, at, [F, jet])
        left0 = t.roller.theta0["left"]  # beta's origin: the loads stage's, so the start's states fit
        rows = cam_jet_rows(J, (left0, t.offset + np.pi - left0), t.p[1])
        t._jets[N] = rows[:, :N], rows[:, N:]
    return t._jets[N]


def cam_start(t: CamTerms, m, alpha):
    """periodic_on_design's ``start``: the loads stage's periodic state of the warm cam (numbers)."""
    state = robust_collocation(t.roller, m, alpha.size, x0=warm_start(t.roller, m, alpha))
    x = state.x if state.success else warm_start(t.roller, m, alpha)
    return lambda s: (x, state.out)


def hold_loaded_band(problem, opti, c, p, order, warm, profile, offset) -> tuple:
    """The loaded stroke at every point of ``problem`` (stroke.judged: loaded) on
    the co-design's unknowns, its band held as one row per point named
    "loaded_stroke at <point>". Returns the points' dicts (loaded_quantities')."""
    t = CamTerms(problem, opti, c, p, order, warm, profile, offset)
    pts = loaded_quantities(t, 0.0, jets=cam_jets, start=cam_start)
    band = next(c for c in loaded_constraints(problem, problem.objective) if c.name == "loaded_stroke")
    g = band.margin(SimpleNamespace(loaded=pts)) - inset_deg(problem, band.sense)
    P = len(pts)
    for i, pt in enumerate(pts):
        rows = g[i] if g.shape[0] == P else ca.vertcat(g[i], g[P + i])  # a minimum only, or the band's two sides
        opti.constrain(f"loaded_stroke at {pt['name']}", rows, lower=0.0, scale=band.scale)
    return pts
