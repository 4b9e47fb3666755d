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
