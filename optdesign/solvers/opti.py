"""A thin casadi.Opti whose variables carry scale and bounds, and whose
constraints carry names, so a failed solve can say what broke and by how much
(after AeroSandbox's optimization/opti.py)."""

import signal
import sys
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass, field

import casadi as ca
import numpy as np


@dataclass
class Named:
    name: str
    expr: object  # g, constrained to lower <= g <= upper (unscaled units)
    lower: float
    upper: float
    scale: float


@dataclass
class OptiSolution:
    success: bool
    exit_status: str
    iterations: int
    time_s: float
    value: object  # callable: expression -> float or array at the final iterate
    stats: dict = field(repr=False, default_factory=dict)
    violations: list = field(default_factory=list)  # failed solves: Violation, worst first

    def what_broke(self, top: int = 3) -> str:
        return what_broke(self.violations, top)


def what_broke(violations, top: int = 3) -> str:
    """'; worst: closure by 0.012 at 17, ...' for a failure message ('' when none)."""
    if not violations:
        return ""
    return "; worst: " + ", ".join(str(v) for v in list(violations)[:top])


@dataclass(frozen=True)
class Violation:
    name: str
    amount: float  # in the constraint's own units
    at: int | None = None  # the element of a vector constraint

    def __str__(self) -> str:
        return f"{self.name} by {self.amount:.4g}" + (f" at {self.at}" if self.at is not None else "")


class Opti(ca.Opti):
    def __init__(self):
        super().__init__()
        self.named: list[Named] = []
        self._scaled: list[tuple] = []  # (x, xs, scale) of every variable
        self._configured = None

    def variable(self, init, scale=None, lower=None, upper=None, n=1):
        """Variable x = scale * x_s; IPOPT sees x_s, of order one."""
        init = np.broadcast_to(np.asarray(init, dtype=float), (n,)).copy()
        if scale is None:
            scale = max(float(np.max(np.abs(init))), 1e-3)
        xs = super().variable(n)
        x = scale * xs
        self._scaled.append((x, xs, scale))
        self.set_initial(xs, init / scale)
        if lower is not None:
            super().subject_to(xs >= np.asarray(lower) / scale)
        if upper is not None:
            super().subject_to(xs <= np.asarray(upper) / scale)
        return x

    def start_at(self, x, value) -> None:
        """Initial guess of a variable made by ``variable``, in its own units."""
        for var, xs, scale in self._scaled:
            if var is x:
                self.set_initial(xs, np.asarray(value, dtype=float) / scale)
                return
        raise KeyError("not a variable of this Opti")

    def constrain(self, name, expr, lower=-np.inf, upper=np.inf, scale=1.0):
        """Named lower <= expr <= upper, scaled by ``scale`` for IPOPT."""
        self.named.append(Named(name, expr, lower, upper, scale))
        if lower == upper:
            super().subject_to(expr / scale == lower / scale)
        else:
            super().subject_to(self.bounded(lower / scale, expr / scale, upper / scale))

    def run(self, verbose=False, max_iter=300, tol=1e-10, expand=True, **ipopt) -> OptiSolution:
        opts = {"print_time": False, "ipopt.max_iter": max_iter, "ipopt.sb": "yes", "ipopt.tol": tol}
        opts["ipopt.bound_relax_factor"] = 0.0  # optima sit on bounds, not 1e-8 past them
        opts["ipopt.print_level"] = 5 if verbose else 0
        opts["show_eval_warnings"] = bool(verbose)  # NaN trial points are IPOPT's business
        opts["expand"] = expand  # MX graph -> SX: cheaper Hessians for small graphs
        opts.update({f"ipopt.{k}": v for k, v in ipopt.items()})
        if self._configured != opts:  # re-solves from new starts reuse the solver
            self.solver("ipopt", opts)
            self._configured = opts
        t0 = time.perf_counter()
        with _interrupts_noted() as interrupted:
            try:
                sol = self.solve()
                value = sol.value
            except RuntimeError:
                value = self.debug.value
        if interrupted:  # CasADi stops IPOPT but returns a status: raise it again
            raise KeyboardInterrupt
        elapsed = time.perf_counter() - t0
        stats = self.stats()
        success = bool(stats.get("success", False))
        return OptiSolution(
            success=success,
            exit_status=str(stats.get("return_status", "unknown")),
            iterations=int(stats.get("iter_count", 0)),
            time_s=elapsed,
            value=value,
            stats=stats,
            violations=[] if success else self.violations(value),
        )

    def violations(self, value, tol: float = 1e-6) -> list:
        """The named constraints broken at the iterate ``value`` gives, worst
        (by amount over ``tol`` times its scale) first."""
        out = []
        for c in self.named:
            try:
                g = np.atleast_1d(np.asarray(value(c.expr), dtype=float)).ravel()
            except RuntimeError:
                continue
            amount = np.maximum(c.lower - g, g - c.upper)
            amount = np.where(np.isnan(g), np.inf, amount)
            i = int(np.argmax(amount))
            if amount[i] > tol * c.scale:
                out.append(Violation(c.name, float(amount[i]), i if g.size > 1 else None))
        return sorted(out, key=lambda v: -v.amount)


@contextmanager
def _interrupts_noted():
    """Note SIGINT during a solve. CasADi's IPOPT interface catches the
    KeyboardInterrupt, stops IPOPT and returns 'NonIpopt_Exception_Thrown' as
    if the solver had failed, so the caller re-raises when the list is set."""
    noted = []
    if threading.current_thread() is not threading.main_thread():
        yield noted
        return
    previous = signal.getsignal(signal.SIGINT)

    def note(signum, frame):
        noted.append(signum)
        if callable(previous):
            previous(signum, frame)  # the default raises KeyboardInterrupt, which stops IPOPT
        raise KeyboardInterrupt

    signal.signal(signal.SIGINT, note)
    stderr, sys.stderr = sys.stderr, _QuietOnInterrupt(sys.stderr, noted)
    try:
        yield noted
    finally:
        signal.signal(signal.SIGINT, previous)
        sys.stderr = stderr


class _QuietOnInterrupt:
    """sys.stderr without CasADi's warnings once interrupted (the CLI says it in one line)."""

    def __init__(self, stream, noted):
        self.stream, self.noted = stream, noted

    def write(self, text):
        if self.noted:  # it writes its warning in pieces
            return len(text)
        return self.stream.write(text)

    def __getattr__(self, name):
        return getattr(self.stream, name)
