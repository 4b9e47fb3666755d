"""The design search as one NLP over (r0, r1, r3, d), built on the Opti wrapper.

The stroke comes from the exact closure model: two extra unknowns, the crank
angles where the left roller turns back, held there by dtheta/dalpha = 0.
Stuck/slack is an epigraph over crank nodes of S = theta_L(a) + theta_L(a - pi).
The NLP is built once; each multi-start only sets new initial values.
"""

from collections.abc import Callable
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from ..loads.loaded_term import inset_deg, loaded_quantities
from ..model.symbolic import theta_function, turning_guesses
from ..problem.schema import VARIABLES, Problem
from ..solvers import Opti
from ..solvers.collocation import stationary_extremes
from .constraints import DEG, constraints_for, judged_loaded, quantities
from .margins import margin_function
from .objectives import objective as get_objective
from .propagation import line_sigma, sigma_of, sigmas

REQUIREMENT_WEIGHT = 100.0  # elastic mode relaxes the stroke requirement last


@dataclass
class DesignNLP:
    opti: Opti
    x: dict  # variable name -> expression
    starters: list = field(default_factory=list)  # (variable, start -> initial value)
    backoff: ca.MX | None = None  # Opti parameter: k of each backed-off constraint (None: nominal)
    backed_off: tuple = ()  # their names, in the order of backoff
    start_near: Callable | None = None  # start -> the start the NLP begins from (None: the start itself)

    def start_from(self, start: dict) -> None:
        if self.start_near is not None:
            start = self.start_near(start)
        for var, guess in self.starters:
            g = np.asarray(guess(start), dtype=float)  # NaN where the start's loop does not close
            self.opti.start_at(var, np.where(np.isfinite(g), g, 0.0))  # (fixed r3, d that cannot close)


def _p0(start, L):
    return [start[n] for n in VARIABLES] + [L]


@dataclass
class Terms:
    """What an objective's NLP term is written in (see design/objectives.py)."""

    problem: Problem
    x: dict  # r0, r1, r3, d -> expression
    p: ca.MX  # [r0, r1, r3, d, L] for the model's CasADi Functions
    stroke_deg: ca.MX
    sizing: list  # normalised sizing margins (>= 0 when met)
    L: float
    opti: Opti
    variable: Callable  # (guess: start -> value, scale, lower=None, upper=None) -> expression
    start_near: Callable | None = None  # a term that needs a feasible start sets it, e.g. to feasible_near
    _projection: dict | None = None

    def feasible_near(self, start: dict, view: str = "kinematic") -> dict:
        """The design nearest ``start`` (scaled by the bounds) that meets every
        constraint of ``view`` (constraints.constraints_for's: the article's
        rules, or "sizing", those without the stroke band under stroke.judged:
        loaded); ``start`` itself when none is found."""
        if self._projection is None:
            self._projection = {}
        if view not in self._projection:
            nlp = build(self.problem, "min_width", self.L, view=view)
            target = nlp.opti.parameter(len(VARIABLES))
            scale = [max(getattr(self.problem.bounds, n).upper / 2, 1.0) for n in VARIABLES]
            nlp.opti.minimize(sum(((nlp.x[n] - target[i]) / scale[i]) ** 2 for i, n in enumerate(VARIABLES)))
            self._projection[view] = nlp, target
        nlp, target = self._projection[view]
        nlp.start_from(start)
        nlp.opti.set_value(target, [start[n] for n in VARIABLES])
        sol = nlp.opti.run(max_iter=self.problem.solver.max_iter)
        return {n: float(sol.value(nlp.x[n])) for n in VARIABLES} if sol.success else start

    def p_at(self, start: dict) -> list:
        """p at a start (numbers), for initial guesses."""
        return _p0(start, self.L)

    def constrain(self, name, expr, lower=-np.inf, upper=np.inf, scale=1.0):
        self.opti.constrain(name, expr, lower=lower, upper=upper, scale=scale)


def build(problem: Problem, objective: str, L: float, elastic: bool = False, robust: bool = False,
          view: str | None = None) -> DesignNLP:
    """The NLP. ``elastic``: every constraint may be broken by a slack >= 0 and
    the weighted sum of slacks is minimised, which names the constraints that
    make a problem infeasible and by how much. ``robust``: every constraint a
    built part must meet is held with a back-off, margin - k sigma_g >= 0,
    sigma_g the first-order propagation of the tolerances (propagation.py);
    k_i is entry i of the parameter ``backoff`` (set it with opti.set_value),
    one per name in ``backed_off``. ``view``: constraints.constraints_for's;
    default "loaded" under stroke.judged: loaded (the periodic states at every
    operating point join the NLP, loads/loaded_term.py)."""
    view = view or ("loaded" if judged_loaded(problem) else None)
    opti = Opti()
    b = problem.bounds
    starters = []

    def variable(guess, scale, lower=None, upper=None, n=1):
        v = opti.variable(init=0.0, scale=scale, lower=lower, upper=upper, n=n)
        starters.append((v, guess))
        return v

    x = {
        n: variable(lambda s, n=n: s[n], max(getattr(b, n).upper / 2, 1.0),
                    getattr(b, n).lower, getattr(b, n).upper)
        for n in VARIABLES
    }
    p = ca.vertcat(x["r0"], x["r1"], x["r3"], x["d"], L)

    turning = [0.0, 0.0]  # the turning-point unknowns, when the exact stroke is used
    extremes = [0.0, 0.0]  # theta_left there

    def exact_stroke():
        th = theta_function("left")
        a_max = variable(lambda s: turning_guesses("left", s["r1"], s["d"])[0], 1.0, np.pi / 2, 1.5 * np.pi)
        a_min = variable(lambda s: turning_guesses("left", s["r1"], s["d"])[1], 1.0, -np.pi / 2, np.pi / 2)
        hi, lo = stationary_extremes(opti, "turning_point", th, a_max, a_min, p)
        turning[:] = a_max, a_min
        extremes[:] = hi, lo
        return DEG * (hi - lo)

    q = quantities(problem, {**x, "L": L}, exact_stroke)
    stroke_deg = q.stroke_deg
    backoff, sigma, names = None, {}, ()
    if robust:
        fn, names = margin_function(problem, objective)
        backoff = opti.parameter(len(names))
        opti.set_value(backoff, np.zeros(len(names)))
        sig = sigma_of(fn(p, *turning)[1], sigmas(problem.tolerances), line_sigma(problem))
        sigma = {n: sig[i] for i, n in enumerate(names)}
    sizing, slacks, penalty = [], {}, 0
    terms = Terms(problem, x, p, stroke_deg, sizing, L, opti, variable)
    if view == "loaded":  # beta = -theta_left there (theta_left0 = 0): its kinematic mid-stroke
        q = replace(q, loaded=loaded_quantities(terms, -0.5 * (extremes[0] + extremes[1])))
    for c in constraints_for(problem, objective, view):
        g = c.margin(q)  # >= 0 when met
        if c.loaded and c.unit == "deg":  # held inside by the 40 nodes' error, so that the judge's figure is in
            g = g - inset_deg(problem, c.sense)
        if c.name in sigma:
            g = g - backoff[names.index(c.name)] * sigma[c.name]
        if elastic:
            slacks[c.name] = variable(lambda s, c=c: c.scale, c.scale, lower=0.0)
            weight = REQUIREMENT_WEIGHT if c.kind == "requirement" else 1.0
            penalty += weight * slacks[c.name] / c.scale
            g = g + slacks[c.name]
        opti.constrain(c.name, g, lower=0.0, scale=c.scale)
        if c.kind == "sizing":
            sizing.append(g / c.scale)

    nlp = DesignNLP(opti, x, starters, backoff, names, start_near=terms.start_near)
    if elastic:
        opti.minimize(penalty)
        return nlp
    row = get_objective(objective, "search")
    _, minimise = row.term(terms)
    opti.minimize(minimise)
    nlp.start_near = terms.start_near
    return nlp
