"""A Ctrl-C that a library catches still stops the command: CasADi turns a
KeyboardInterrupt raised inside a Function call into a RuntimeError, which a
caller may take for a failed evaluation (seen as a missed Ctrl-C in the design
search, and run-all going on to exit 0). Once noted, no folder is committed."""

import os
import signal
import sys

import pytest

from optdesign import cli
from optdesign.output import INTERRUPTS, OutputDir, interrupts_noted


def swallowed_ctrl_c():
    try:
        os.kill(os.getpid(), signal.SIGINT)
    except KeyboardInterrupt:
        pass  # what a library's `except` does to it


def test_a_noted_interrupt_commits_nothing(tmp_path):
    target = tmp_path / "out"
    with interrupts_noted():
        with pytest.raises(KeyboardInterrupt):
            with OutputDir(target) as out:
                out.write_json("summary.json", {"a": 1})
                swallowed_ctrl_c()
    assert INTERRUPTS and not target.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # no staging, no lock


def test_the_command_exits_130_when_a_library_swallowed_the_ctrl_c(tmp_path, monkeypatch, capsys):
    def run(args):  # a command whose library caught the KeyboardInterrupt and went on
        swallowed_ctrl_c()
        return 0

    parser = cli.build_parser()
    args = parser.parse_args(["schema"])
    monkeypatch.setattr(cli, "build_parser", lambda: type("P", (), {"parse_args": lambda self, argv: args})())
    monkeypatch.setattr(args, "run", run, raising=False)
    assert cli.main(["schema"]) == 130
    assert "interrupted" in capsys.readouterr().err


def test_a_swallowed_ctrl_c_stops_the_next_solve_and_the_next_loop_step(capsys):
    """Not at the end of the run (seen: run-all went on for 78 s before exiting 130)."""
    from optdesign import options
    from optdesign.solvers.opti import Opti

    opti = Opti()
    x = opti.variable(1.0)
    opti.minimize((x - 2) ** 2)
    steps = []
    with interrupts_noted():
        assert opti.run().success  # before any Ctrl-C
        swallowed_ctrl_c()
        with pytest.raises(KeyboardInterrupt):
            opti.run()
        with pytest.raises(KeyboardInterrupt):
            for i in options.progress(range(3), "loop"):
                steps.append(i)
    assert steps == []
    assert INTERRUPTS and opti.run().success  # after the command: a notebook's next one runs


def test_a_ctrl_c_raised_in_a_destructor_is_not_reported(monkeypatch):
    """Python reports an exception it cannot raise ('Exception ignored in ...'
    with a traceback, on stderr); the noted Ctrl-C stops the run anyway, so
    its report goes. Other such exceptions are still reported."""
    class Finalised:
        def __init__(self, error):
            self.error = error

        def __del__(self):
            if self.error:
                raise ValueError("a real bug")
            os.kill(os.getpid(), signal.SIGINT)  # the handler raises here, inside __del__

    reported = []
    monkeypatch.setattr(sys, "unraisablehook", reported.append)
    with interrupts_noted():
        Finalised(error=False)  # collected at once
        assert INTERRUPTS and reported == []
        Finalised(error=True)
    assert [type(r.exc_value) for r in reported] == [ValueError]
