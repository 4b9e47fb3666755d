"""A parametric NLP built once and re-solved with new parameter values: the
path for a problem that is solved many times with the same structure (the
loads stage's periodic collocation over sweeps and designs), where Opti's
per-solve bookkeeping and its fixed variable scales do not fit.

It is the same solver path as ``Opti.run``: options from ``ipopt_options``,
the ``Header`` of every solve, the ``interrupts_raised`` guard."""

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .ipopt import Header, interrupts_raised, ipopt_options


@dataclass
class ParametricSolution(Header):
    x: np.ndarray = None  # the unknowns at the final iterate
    stats: dict = None


class ParametricNLP:
    """min f(x, p) s.t. lbg <= g(x, p) <= ubg, lbx <= x <= ubx, with p set per solve.

    ``solve_keywords`` are this problem's own ``ipopt_options`` keywords
    (max_iter, tol, expand and IPOPT options); the solver is rebuilt only when
    the options differ (the run options' verbose or time limit changed between solves)."""

    def __init__(self, name: str, x, p, g, f=0, jacobian=None, **solve_keywords):
        """``jacobian``: g's Jacobian in x as an expression of (x, p), when it is
        cheaper than CasADi's own (blocks.block_jacobian)."""
        self.name = name
        self.nlp = {"x": x, "p": p, "g": g, "f": f}
        self.keywords = solve_keywords
        self.derivatives = {} if jacobian is None else {"jac_g": ca.Function("nlp_jac_g", [x, p], [g, jacobian])}
        self._solver, self._opts = None, None

    def solver(self):
        opts = ipopt_options(**self.keywords)
        if opts != self._opts:
            self._solver, self._opts = ca.nlpsol(self.name, "ipopt", self.nlp, {**opts, **self.derivatives}), opts
        return self._solver

    def solve(self, x0, p, lbg=0.0, ubg=0.0, lbx=-np.inf, ubx=np.inf) -> ParametricSolution:
        solver = self.solver()
        t0 = time.perf_counter()
        with interrupts_raised():
            r = solver(x0=x0, p=p, lbg=lbg, ubg=ubg, lbx=lbx, ubx=ubx)
        stats = solver.stats()
        return ParametricSolution(**Header.of(stats, time.perf_counter() - t0),
                                  x=np.asarray(r["x"], float).ravel(), stats=stats)
