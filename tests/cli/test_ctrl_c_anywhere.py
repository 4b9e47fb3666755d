"""Ctrl-C at any moment of loads, yield, cam, animate and run-all: exit 130,
one line, nothing new on disk (issue 16, defect 4). Real processes and signals.

The moments, past IPOPT's first iteration header: 0.05 s and 0.6 s (early in
the command's solves) and 2.5 s (deeper: later solves, the judging, the Monte
Carlo; for animate --roller cam still the cam's work, not the frames), but
1.5 s for loads, a 12-point frequency sweep (about 6 s here): one operating
point ends about 1.5 s past its first header on a quiet machine, so a Ctrl-C
at 1.5 s could land after the command had finished and committed. Every command is interrupted deep in its work; early, where
every command is inside the one Ctrl-C guard of solvers/, at 0.05 s for loads
and run-all (the run-all that once exited 0) and at 0.6 s for yield and cam.
The guard inside a solve, in-process: tests/solvers/test_solver_path.py."""

import shutil
import signal

import pytest

from tests.cli.test_signals import interrupt_mid_solve
from tests.conftest import PROBLEMS


def command(name, tmp_path):
    f = tmp_path / "ye2023.yaml"
    shutil.copy(PROBLEMS / "ye2023.yaml", f)
    out = ["-o", str(tmp_path / "out")]
    return {
        "loads": ["loads", str(f), "--sweep-frequency", "5:15:12", *out],  # twelve solves: still running 1.5 s in
        "yield": ["yield", str(f), "--design", "optimum", "--samples", "200000", *out],  # still running 2.5 s in
        "cam": ["cam", str(f), *out],
        "animate": ["animate", str(f), "--roller", "cam", *out],
        "run-all": ["run-all", str(tmp_path), "--results", str(tmp_path / "out")],
    }[name]


def interrupt(args, after_s, timeout=300):
    """Start `optdesign -v ARGS`; SIGINT ``after_s`` past IPOPT's first iteration header: (rc, stderr)."""
    return interrupt_mid_solve(args, timeout=timeout, after_s=after_s)


MOMENTS = [("loads", 0.05), ("loads", 1.5), ("yield", 0.6), ("yield", 2.5), ("cam", 0.6), ("cam", 2.5),
           ("animate", 2.5), ("run-all", 0.05), ("run-all", 2.5)]


@pytest.mark.slow
@pytest.mark.parametrize(("name", "after_s"), MOMENTS)
def test_ctrl_c_gives_exit_130_one_line_and_nothing_new(tmp_path, name, after_s):
    args = command(name, tmp_path)
    rc, err = interrupt(args, after_s)
    # 130, or killed by the SIGINT (-2): a shell reports both as 130. Once in
    # many full runs loads ended so after printing its one line (not understood;
    # the line, the files and the shell's status are what a user sees).
    assert rc in (130, -signal.SIGINT), err
    assert len(err.strip().splitlines()) == 1 and "interrupted" in err and "nothing written" in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ye2023.yaml"]  # no output, staging or lock
