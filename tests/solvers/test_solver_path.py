"""The one solver path: its options follow the run options, and a Ctrl-C
inside a solve comes out of it as KeyboardInterrupt (CasADi swallows it
otherwise, as the status NonIpopt_Exception_Thrown)."""

import os
import signal
import threading
import time
from contextlib import contextmanager

import pytest

from optdesign import options
from optdesign.loads import periodic
from optdesign.loads.params import load_model
from optdesign.loads.rollers import CircleRoller
from optdesign.problem import design_of
from optdesign.solvers import ipopt_options, parametric


def test_options_follow_the_run_options():
    assert ipopt_options()["ipopt.print_level"] == 0
    assert "ipopt.max_wall_time" not in ipopt_options()
    with options.using(verbose=True, time_limit_s=2.5):
        opts = ipopt_options(max_iter=7, mu_init=0.1)
    assert opts["ipopt.print_level"] == 5 and opts["ipopt.max_wall_time"] == 2.5
    assert opts["ipopt.max_iter"] == 7 and opts["ipopt.mu_init"] == 0.1


@pytest.fixture(scope="module")
def circle_and_model(ye2023):
    return CircleRoller(design_of(ye2023)), load_model(ye2023, "frequency")


def test_the_wall_clock_limit_stops_a_loads_solve(circle_and_model):
    circle, m = circle_and_model
    with options.using(time_limit_s=1e-4):
        p = periodic.collocation(circle, m, 360)
    assert not p.success and p.exit_status == "Maximum_WallTime_Exceeded"


@contextmanager
def sigint_after_solve_begins(delay_s: float):
    """Send SIGINT to this process ``delay_s`` after the guarded solve has begun
    (the real guard; only its entry is watched)."""
    real = parametric.interrupts_raised
    began = threading.Event()

    @contextmanager
    def watched():
        with real():
            began.set()
            yield

    def send():
        if began.wait(30.0):
            time.sleep(delay_s)
            os.kill(os.getpid(), signal.SIGINT)

    parametric.interrupts_raised = watched
    sender = threading.Thread(target=send, daemon=True)
    sender.start()
    try:
        yield
    finally:
        parametric.interrupts_raised = real
        sender.join()


def test_ctrl_c_in_a_loads_solve_raises_and_runs_no_fallback(circle_and_model, monkeypatch):
    """At 3000 nodes the solve takes seconds; SIGINT 0.2 s into it must stop it
    with KeyboardInterrupt, not a failed status that robust_collocation would
    answer with its fallback (solve_ivp, then a second solve)."""
    circle, m = circle_and_model
    fallback = []

    def integrate(*args, **kw):
        fallback.append(args)
        raise RuntimeError("the fallback ran")  # robust_collocation then returns the failed solve

    monkeypatch.setattr(periodic, "integrate", integrate)
    handler = signal.getsignal(signal.SIGINT)
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt), sigint_after_solve_begins(0.2):
        periodic.robust_collocation(circle, m.with_(frequency=17.0), 3000)
    assert time.perf_counter() - t0 < 30.0
    assert fallback == []
    assert signal.getsignal(signal.SIGINT) is handler  # the guard puts the handler back



def small_nlp(objective):
    """(opti, c, x): a parameter p = 1.3, two shared variables c and a vector x
    under one vector constraint, and ``objective(c, x)``."""
    import casadi as ca
    import numpy as np

    from optdesign.solvers import Opti

    opti = Opti()
    c = opti.variable(init=[0.5, 0.5], n=2)
    x = opti.variable(init=np.ones(6), n=6)
    p = opti.parameter()
    opti.set_value(p, 1.3)
    opti.constrain("ring", x**2 + c[0] * ca.sin(x) - p * c[1], upper=0.0)
    opti.minimize(objective(c, x))
    return opti, c, x


def test_each_way_of_expanding_gives_the_same_optimum():
    """expand True (SX graph), False (MX) and DERIVATIVES (MX derivatives made
    SX, the cam's) solve one NLP to the same point and multipliers."""
    import casadi as ca
    import numpy as np

    from optdesign.solvers import DERIVATIVES

    found = {}
    for expand in (True, False, DERIVATIVES):
        opti, c, x = small_nlp(lambda c, x: ca.sumsqr(x - 2.0) + (1 - c[0]) ** 2 + 100 * (c[1] - c[0] ** 2) ** 2)
        sol = opti.run(expand=expand, tol=1e-12)
        assert sol.success, (expand, sol.exit_status)
        found[expand] = np.concatenate([np.ravel(sol.value(c)), np.ravel(sol.value(x)), np.ravel(sol.value(opti.lam_g))])
    assert np.allclose(found[True], found[False], atol=1e-9)
    assert np.allclose(found[True], found[DERIVATIVES], atol=1e-9)


def test_the_expanded_derivatives_match_finite_differences():
    """DERIVATIVES' grad_f, jac_g and hess_lag against central differences of
    the objective, the constraints and the Lagrangian's gradient."""
    import casadi as ca
    import numpy as np

    opti, _, _ = small_nlp(lambda c, x: ca.sumsqr(x - 2.0) * c[1] + (1 - c[0]) ** 2 + ca.exp(c[0] * x[0]))
    d = opti._expanded_derivatives()
    rng = np.random.default_rng(3)
    w, lam = rng.uniform(0.2, 1.5, opti.nx), rng.uniform(-1, 1, opti.ng)
    f = ca.Function("f", [opti.x, opti.p], [opti.f, opti.g])
    grad_lag = lambda w: d["grad_f"](w, 1.3)[1].full().ravel() + d["jac_g"](w, 1.3)[1].full().T @ lam  # noqa: E731
    h = 1e-6
    for i in range(opti.nx):
        e = np.zeros(opti.nx)
        e[i] = h
        (fp, gp), (fm, gm) = f(w + e, 1.3), f(w - e, 1.3)
        assert float(d["grad_f"](w, 1.3)[1][i]) == pytest.approx(float(fp - fm) / (2 * h), rel=1e-6, abs=1e-8)
        jac = d["jac_g"](w, 1.3)[1].full()[:, i]
        assert np.allclose(jac, (gp - gm).full().ravel() / (2 * h), rtol=1e-6, atol=1e-8)
        U = d["hess_lag"](w, 1.3, 1.0, lam).full()
        H = U + U.T - np.diag(np.diag(U))
        assert np.allclose(H[:, i], (grad_lag(w + e) - grad_lag(w - e)) / (2 * h), rtol=1e-5, atol=1e-6)


def test_the_expanded_derivatives_follow_a_changed_nlp():
    """A re-solve from a new start reuses the derivatives (and so the solver);
    a constraint or objective added after a DERIVATIVES run is in the next
    one's derivatives."""
    import casadi as ca
    import numpy as np

    from optdesign.solvers import DERIVATIVES

    opti, c, x = small_nlp(lambda c, x: ca.sumsqr(x - 2.0) + ca.sumsqr(c))
    first = opti.run(expand=DERIVATIVES, tol=1e-12)
    made = opti._expanded_derivatives()["hess_lag"]
    opti.start_at(x, 0.5 * np.ones(6))
    assert opti.run(expand=DERIVATIVES, tol=1e-12).success
    assert opti._expanded_derivatives()["hess_lag"] is made
    opti.constrain("cap", x[0], upper=0.5)
    assert opti._expanded_derivatives()["hess_lag"] is not made
    opti.minimize(ca.sumsqr(x - 2.0) + ca.sumsqr(c - 1.0))
    again = opti.run(expand=DERIVATIVES, tol=1e-12)
    assert first.success and again.success
    assert float(first.value(x[0])) > 0.6
    assert float(again.value(x[0])) == pytest.approx(0.5, abs=1e-8)


def test_a_ctrl_c_while_the_solve_guard_is_entered_leaves_stderr_and_the_handler_as_they_were(monkeypatch):
    """A SIGINT that lands between the guard's two swaps (its SIGINT handler,
    its quiet stderr) must not leave either behind: with the quiet stderr left
    in place the CLI's one interrupt line was swallowed (exit 130, nothing on
    stderr, seen once in CI)."""
    import signal
    import sys

    from optdesign.solvers import ipopt

    class Landed(ipopt._QuietOnInterrupt):
        def __init__(self, *args):
            super().__init__(*args)
            raise KeyboardInterrupt  # the Ctrl-C, right after the handler went in

    monkeypatch.setattr(ipopt, "_QuietOnInterrupt", Landed)
    handler, stderr = signal.getsignal(signal.SIGINT), sys.stderr
    with pytest.raises(KeyboardInterrupt):
        with ipopt.interrupts_raised():
            pass
    assert signal.getsignal(signal.SIGINT) is handler and sys.stderr is stderr
