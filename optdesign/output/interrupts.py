"""Ctrl-C during a command: noted, raised, and held off while a commit runs
(so a commit is whole), and what an interrupt leaves on disk (COMMITTED)."""

import signal
import sys
import threading
from contextlib import contextmanager
from pathlib import Path


class InterruptedAfterCommit(KeyboardInterrupt):
    """Ctrl-C came during a commit, which was completed first: ``target``
    holds the complete new set."""

    def __init__(self, target: Path):
        super().__init__(str(target))
        self.target = target


# Every folder this process committed, in order: what an interrupt leaves on disk.
COMMITTED: list[Path] = []

# The SIGINTs of the run under ``interrupts_noted``. A library may catch the
# KeyboardInterrupt (CasADi turns one raised inside a Function call into a
# RuntimeError, which a caller can take for a failed evaluation); noted here,
# it still stops the run: no folder is committed once one is noted.
INTERRUPTS: list[int] = []


@contextmanager
def interrupts_noted():
    """A command's whole run: each SIGINT is noted, then raised as KeyboardInterrupt."""
    INTERRUPTS.clear()
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def note(signum, frame):
        INTERRUPTS.append(signum)
        raise KeyboardInterrupt

    def unraisable(info):  # raised in a destructor or weakref callback: noted, so not reported
        if not (INTERRUPTS and isinstance(info.exc_value, KeyboardInterrupt)):
            hook(info)

    previous, hook = signal.signal(signal.SIGINT, note), sys.unraisablehook
    sys.unraisablehook = unraisable
    _NOTING.append(True)
    try:
        yield
    finally:
        _NOTING.pop()
        signal.signal(signal.SIGINT, previous)
        sys.unraisablehook = hook


_NOTING: list = []  # one entry per interrupts_noted block running now


def stop_if_interrupted() -> None:
    """Raise KeyboardInterrupt if a Ctrl-C was noted, during the command that
    is running, that something caught (a library's ``except``, a destructor):
    called before each solve and at each step of a long loop, so such a Ctrl-C
    stops the run within a step instead of letting it go on to the end and
    commit nothing. After the command (INTERRUPTS still says what it met),
    nothing: a notebook's next command runs."""
    if _NOTING and INTERRUPTS:
        raise KeyboardInterrupt


@contextmanager
def _no_interrupts(target: Path):
    """SIGINT waits until the commit is done: the handler only records it for
    the commit's duration (a signal mask would hold only in this thread, and
    the signal may land in another one), and InterruptedAfterCommit follows."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    got = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: got.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if got:
        raise InterruptedAfterCommit(target)


def caused_by_interrupt(exc: BaseException) -> bool:
    """A KeyboardInterrupt is ``exc`` or its cause or context (or theirs): a
    Ctrl-C inside a CasADi call made from numpy or scipy surfaces as a
    SystemError "... returned a result with an exception set"."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False
