"""A thin casadi.Opti whose variables carry scale and bounds, and whose
constraints carry names, so a failed solve can say what broke and by how much
(after AeroSandbox's optimization/opti.py)."""

import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .blocks import blocked_derivatives
from .ipopt import Header, interrupts_raised, ipopt_options

DERIVATIVES = "derivatives"  # Opti.run's expand: differentiate as MX, evaluate as SX


@dataclass
class Named:
    name: str
    expr: object  # g, constrained to lower <= g <= upper (unscaled units)
    lower: object  # a float, or a parameter (MX)
    upper: object
    scale: float
    start: int = 0  # its first row of g


@dataclass
class OptiSolution(Header):
    value: object = None  # callable: expression -> float or array at the final iterate
    stats: dict = field(repr=False, default_factory=dict)
    violations: list = field(default_factory=list)  # failed solves: Violation, worst first

    def what_broke(self, top: int = 3) -> str:
        return what_broke(self.violations, top)


def what_broke(violations, top: int = 3) -> str:
    """'; worst: closure by 0.012 at 17, ...' for a failure message ('' when none)."""
    if not violations:
        return ""
    return "; worst: " + ", ".join(str(v) for v in list(violations)[:top])


@dataclass
class Block:
    rows: ca.Function  # (u, q) -> one block's rows of g
    U: object  # MX, one column per block: its unknowns (affine in the NLP's)
    Q: object  # MX, one column per block: its parameters
    at: np.ndarray  # the rows of g each block gives, one column per block
    cut: list  # the expressions only the blocks' rows use


@dataclass(frozen=True)
class Violation:
    name: str
    amount: float  # in the constraint's own units
    at: int | None = None  # the element of a vector constraint

    def __str__(self) -> str:
        how = f"by {self.amount:.4g}" if np.isfinite(self.amount) else "not finite at the last iterate (the model has no value there)"
        return f"{self.name} {how}" + (f" at {self.at}" if self.at is not None else "")


class Opti(ca.Opti):
    def __init__(self):
        super().__init__()
        self.named: list[Named] = []
        self._scaled: list[tuple] = []  # (x, xs, scale) of every variable
        self._configured = None
        self._derivatives = None  # (NLP version, functions): see _expanded_derivatives
        self._version = 0  # bumped by every change to the NLP
        self.preferred: dict = {}  # this problem's own IPOPT options (see prefer)
        self.rows = 0  # rows of g so far
        self.blocks: list[Block] = []  # rows whose derivatives come from one block's (see block)
        # the other rows differentiated on their SX graph (True) or as MX, then made SX: the cam's
        # rest builds faster as MX (0.8 against 1.6 CPU-s); the loaded design search's reads the
        # blocks' node Functions for numbers that are constant there, which SX folds (0.5 against 3.8)
        self.rest_sx = False

    def variable(self, init, scale=None, lower=None, upper=None, n=1):
        """Variable x = scale * x_s; IPOPT sees x_s, of order one."""
        init = np.broadcast_to(np.asarray(init, dtype=float), (n,)).copy()
        if scale is None:
            scale = max(float(np.max(np.abs(init))), 1e-3)
        self._version += 1
        xs = super().variable(n)
        x = scale * xs
        self._scaled.append((x, xs, scale))
        self.set_initial(xs, init / scale)
        if lower is not None and upper is not None and np.array_equal(lower, upper):  # fixed: one equality,
            self._subject(xs == np.asarray(lower) / scale)  # not two opposing bounds (no interior)
            return x
        if lower is not None:
            self._subject(xs >= np.asarray(lower) / scale)
        if upper is not None:
            self._subject(xs <= np.asarray(upper) / scale)
        return x

    def start_at(self, x, value) -> None:
        """Initial guess of a variable made by ``variable``, in its own units."""
        for var, xs, scale in self._scaled:
            if var is x:
                self.set_initial(xs, np.asarray(value, dtype=float) / scale)
                return
        raise KeyError("not a variable of this Opti")

    def constrain(self, name, expr, lower=-np.inf, upper=np.inf, scale=1.0):
        """Named lower <= expr <= upper, scaled by ``scale`` for IPOPT; a bound
        may be a parameter (an NLP made once and solved for many numbers), or
        one side an expression of the unknowns (moved into the row)."""
        self._version += 1
        if self._unknown(lower):  # IPOPT's bounds are numbers: lower(x) <= g becomes 0 <= g - lower(x)
            assert not isinstance(upper, ca.MX) and np.all(np.isinf(upper)), name
            expr, lower = expr - lower, 0.0
        elif self._unknown(upper):  # g <= upper(x) becomes 0 <= upper(x) - g
            assert not isinstance(lower, ca.MX) and np.all(np.isinf(lower)), name
            expr, lower, upper = upper - expr, 0.0, np.inf
        self.named.append(Named(name, expr, lower, upper, scale, self.rows))
        if not isinstance(lower, ca.MX) and not isinstance(upper, ca.MX) and lower == upper:
            self._subject(expr / scale == lower / scale)
        else:
            self._subject(self.bounded(lower / scale, expr / scale, upper / scale))

    def _subject(self, constraint) -> None:
        self.rows += constraint.numel()
        super().subject_to(constraint)

    def _unknown(self, bound) -> bool:
        """Whether a bound depends on the unknowns (not a number or a parameter)."""
        return isinstance(bound, ca.MX) and not self.advanced.is_parametric(bound)

    def subject_to(self, constraint):
        self._version += 1
        self._subject(constraint)

    def block(self, rows: ca.Function, U, Q, at, cut) -> None:
        """Declare rows of g made of blocks: ``rows(U[:, k], Q[:, k])`` are the
        rows ``at[:, k]`` of g (scaled as IPOPT sees them), U affine in the
        unknowns, Q parametric; ``cut``: the expressions only those rows use.
        DERIVATIVES then takes one block's Jacobian and Hessian, maps them over
        the blocks and scatters them; the other rows keep their own."""
        self._version += 1
        self.blocks.append(Block(rows, U, Q, np.asarray(at, dtype=int), list(cut)))

    def minimize(self, *args):
        self._version += 1
        return super().minimize(*args)

    def parameter(self, *args):
        self._version += 1
        return super().parameter(*args)

    def prefer(self, **ipopt) -> None:
        """IPOPT options this problem wants on every run (a part of the NLP that
        knows its own difficulty sets them; a run's own keywords win)."""
        self.preferred.update(ipopt)

    def run(self, verbose=None, max_iter=300, tol=1e-10, expand=True, **ipopt) -> OptiSolution:
        """Solve from the current initial values, with ``ipopt_options`` (IPOPT's
        log as the current run options say, unless ``verbose`` is given).
        ``expand``: True, the graph is made SX and differentiated there; False,
        the MX graph and its derivatives are evaluated as MX; DERIVATIVES, the
        derivatives are taken on the MX graph, then each made SX. Declared
        blocks (``block``) give their rows' derivatives under True and
        DERIVATIVES alike, the other rows' made SX."""
        opts = ipopt_options(max_iter=max_iter, tol=tol, expand=expand is True, verbose=verbose,
                             **{**self.preferred, **ipopt})
        if expand == DERIVATIVES or (expand and self.blocks):  # declared blocks: their derivatives, the rest SX
            opts.update(self._expanded_derivatives())
        if self._configured != opts:  # re-solves from new starts reuse the solver
            self.solver("ipopt", opts)
            self._configured = opts
        t0 = time.perf_counter()
        with interrupts_raised():
            try:
                sol = self.solve()
                value = sol.value
            except RuntimeError:
                value = self.debug.value
        stats = self.stats()
        header = Header.of(stats, time.perf_counter() - t0)
        violations = [] if header["success"] else self.violations(value)
        return OptiSolution(**header, value=value, stats=stats, violations=violations)

    def _expanded_derivatives(self) -> dict:
        """nlpsol's grad_f, jac_g and hess_lag, differentiated as MX and made SX;
        made again only when the NLP changed since (a re-solve from a new start
        reuses them, and so the solver). For a graph whose every node shares a
        few variables (a cam's Fourier coefficients), SX differentiation of the
        whole graph is slow to build and MX derivatives are slow to evaluate."""
        if self._derivatives is None or self._derivatives[0] != self._version:
            if self.blocks:
                self._derivatives = self._version, blocked_derivatives(self)
                return self._derivatives[1]
            x, p, f, g = self.x, self.p, self.f, self.g
            sigma, lam = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", g.numel())
            hess = ca.triu(ca.hessian(sigma * f + ca.dot(lam, g), x)[0])
            self._derivatives = self._version, {
                "grad_f": ca.Function("nlp_grad_f", [x, p], [f, ca.gradient(f, x)]).expand(),
                "jac_g": ca.Function("nlp_jac_g", [x, p], [g, ca.jacobian(g, x)]).expand(),
                "hess_lag": ca.Function("nlp_hess_l", [x, p, sigma, lam], [hess]).expand(),
            }
        return self._derivatives[1]

    def violations(self, value, tol: float = 1e-6) -> list:
        """The named constraints broken at the iterate ``value`` gives, worst
        (by amount over ``tol`` times its scale) first."""
        out = []
        for c in self.named:
            try:
                g = np.atleast_1d(np.asarray(value(c.expr), dtype=float)).ravel()
            except RuntimeError:
                continue
            lower, upper = (np.asarray(value(b), dtype=float).ravel() if isinstance(b, ca.MX) else b
                            for b in (c.lower, c.upper))
            amount = np.maximum(lower - g, g - upper)
            amount = np.where(np.isnan(g), np.inf, amount)
            i = int(np.argmax(amount))
            if amount[i] > tol * c.scale:
                out.append(Violation(c.name, float(amount[i]), i if g.size > 1 else None))
        return sorted(out, key=lambda v: -v.amount)
