"""Ctrl-C during an IPOPT solve stops the run: exit 130, one line, nothing new written."""

import os
import signal
import subprocess
import sys
import time

import pytest

from optdesign.cli import main
from tests.conftest import ROOT, minimal_file, problem_file

pytestmark = pytest.mark.slow  # real processes, interrupted

SOLVING = "iter    objective"  # IPOPT's iteration header (shown with -v)


def slow_problem(folder, name):
    """ye2023 with enough crank nodes that one start takes about a second or more."""
    return problem_file(folder, name, **{"solver.nodes": 600, "solver.starts": 8, "solver.max_iter": 3000})


def interrupt_mid_solve(args, timeout=120, after_s=0.2):
    """Start `optdesign -v ARGS`, send SIGINT once IPOPT iterates; (rc, stderr)."""
    p = subprocess.Popen([sys.executable, "-u", "-m", "optdesign.cli", "-v", *args], cwd=ROOT,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        for line in p.stdout:
            if SOLVING in line:
                time.sleep(after_s)  # by default inside the first solve, which lasts about a second
                p.send_signal(signal.SIGINT)
                break
        p.stdout.read()
        err = p.stderr.read()
        return p.wait(timeout=timeout), err
    finally:
        if p.poll() is None:
            os.kill(p.pid, signal.SIGKILL)


def test_sigint_during_optimize_exits_130_with_one_line_and_writes_nothing(tmp_path):
    f = slow_problem(tmp_path, "slow")
    out = tmp_path / "out"
    rc, err = interrupt_mid_solve(["optimize", str(f), "-o", str(out)])
    assert rc == 130, err
    assert len(err.strip().splitlines()) == 1 and "interrupted" in err, err
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == ["slow.yaml"]  # no staging left either


def test_sigint_stops_run_all_before_the_next_problem(tmp_path):
    folder = tmp_path / "problems"
    folder.mkdir()
    slow_problem(folder, "a-first")
    slow_problem(folder, "b-second")
    results = tmp_path / "results"
    rc, err = interrupt_mid_solve(["run-all", str(folder), "--results", str(results)])
    assert rc == 130, err
    assert len(err.strip().splitlines()) == 1, err
    assert not results.exists() or list(results.iterdir()) == []


def test_sigint_during_the_commit_waits_for_it_and_leaves_a_complete_set(tmp_path):
    """The interrupt lands between the two renames: the commit still completes."""
    f = minimal_file(tmp_path)
    out = tmp_path / "out"
    args = ["simulate", str(f), "--points", "720", "-o", str(out)]
    assert main([*args, "--set", "r0=1.6"]) == 0  # the old set (in-process: only the interrupted run needs its own)
    p = subprocess.Popen([sys.executable, "-u", "-m", "optdesign.cli", *args], cwd=ROOT, text=True,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         env={**os.environ, "OPTDESIGN_TEST_SLOW_COMMIT": "0.3"})  # as kill_at
    try:
        for line in p.stderr:
            if line.strip() == "optdesign-test: old-moved-aside":
                p.send_signal(signal.SIGINT)
                break
        err = p.stderr.read()
        assert p.wait(timeout=60) == 130, err
    finally:
        if p.poll() is None:
            os.kill(p.pid, signal.SIGKILL)
    assert "interrupted" in err, err
    assert sorted(x.name for x in tmp_path.iterdir()) == ["out", "p.yaml"]  # no .old-* or .staging-* left
    assert sorted(x.name for x in out.iterdir()) == ["kinematics.csv", "kinematics.pdf", "summary.json"]
    fresh = tmp_path / "fresh"
    assert main([*args[:-1], str(fresh)]) == 0
    assert (out / "kinematics.csv").read_bytes() == (fresh / "kinematics.csv").read_bytes()  # the new set
