"""The one way this package talks to IPOPT: its options, the header every
solve reports, and the guard that turns a Ctrl-C inside a solve into a
KeyboardInterrupt out of it.

Every NLP, whether written on ``Opti`` (opti.py) or as a parametric
``nlpsol`` built once and re-solved (``ParametricNLP``, nlp.py), gets its
options from ``ipopt_options`` and its header from ``Header``, and runs
inside ``interrupts_raised``."""

import signal
import sys
import threading
from contextlib import contextmanager
from dataclasses import dataclass

from .. import options
from ..output import stop_if_interrupted


@dataclass
class Header:
    """What every solve reports first (IPOPT's own words and counts)."""

    success: bool
    exit_status: str  # IPOPT's return_status (e.g. Solve_Succeeded)
    iterations: int
    time_s: float

    @classmethod
    def of(cls, stats: dict, time_s: float) -> dict:
        """The header fields from a CasADi solver's stats, as keywords."""
        return dict(success=bool(stats.get("success", False)),
                    exit_status=str(stats.get("return_status", "unknown")),
                    iterations=int(stats.get("iter_count", 0)), time_s=float(time_s))


def ipopt_options(max_iter: int = 300, tol: float = 1e-10, expand: bool = True, verbose: bool | None = None,
                  **ipopt) -> dict:
    """The nlpsol options of one solve: the package's defaults, the current
    run options (``optdesign.options.current()``: IPOPT's log when verbose, its
    wall-clock limit ``max_wall_time`` from ``time_limit_s``) and the
    problem's own IPOPT keywords (``ipopt``, without the ``ipopt.`` prefix).
    ``verbose`` None (the default) reads the log switch from the run options."""
    run = options.current()
    opts = {"print_time": False, "ipopt.max_iter": max_iter, "ipopt.sb": "yes", "ipopt.tol": tol}
    opts["ipopt.bound_relax_factor"] = 0.0  # optima sit on bounds, not 1e-8 past them
    verbose = run.verbose if verbose is None else bool(verbose)
    opts["ipopt.print_level"] = 5 if verbose else 0
    opts["show_eval_warnings"] = verbose  # NaN trial points are IPOPT's business
    opts["expand"] = expand  # MX graph -> SX: cheaper Hessians for small graphs
    if run.time_limit_s is not None:
        opts["ipopt.max_wall_time"] = float(run.time_limit_s)
    opts.update({f"ipopt.{k}": v for k, v in ipopt.items()})
    return opts


@contextmanager
def interrupts_raised():
    """Run a solve so that a SIGINT during it raises KeyboardInterrupt after it.

    CasADi's IPOPT interface catches the KeyboardInterrupt our handler raises
    inside a callback, stops IPOPT and returns 'NonIpopt_Exception_Thrown' as
    if the solver had failed; so the interrupt is noted and raised again once
    CasADi returns (a caller never sees the failed status, and no fallback
    re-solve runs). CasADi's warnings after the interrupt are kept off stderr
    (the CLI says it in one line). Off the main thread, signals go elsewhere:
    the block runs unguarded."""
    stop_if_interrupted()  # a Ctrl-C something caught since the last solve
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    noted = []
    previous = signal.getsignal(signal.SIGINT)

    def note(signum, frame):
        noted.append(signum)
        if callable(previous):
            previous(signum, frame)  # the default raises KeyboardInterrupt, which stops IPOPT
        raise KeyboardInterrupt

    stderr = sys.stderr
    try:  # both swaps inside: a Ctrl-C between them must not leave the quiet stderr behind
        signal.signal(signal.SIGINT, note)
        sys.stderr = _QuietOnInterrupt(stderr, noted)
        yield
    except KeyboardInterrupt:
        raise
    except Exception:
        if not noted:
            raise
        raise KeyboardInterrupt from None  # CasADi's error after the interrupt
    finally:  # stderr first: a Ctrl-C the restored handler raises must not leave the quiet one behind
        sys.stderr = stderr
        signal.signal(signal.SIGINT, previous)
    if noted:
        raise KeyboardInterrupt


class _QuietOnInterrupt:
    """sys.stderr without CasADi's warnings once interrupted."""

    drops_text = True  # the CLI's interrupt line goes beneath it (cli._stderr)

    def __init__(self, stream, noted):
        self.stream, self.noted = stream, noted

    def write(self, text):
        if self.noted:  # it writes its warning in pieces
            return len(text)
        return self.stream.write(text)

    def __getattr__(self, name):
        return getattr(self.stream, name)
