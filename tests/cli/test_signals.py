"""Ctrl-C during an IPOPT solve stops the run: exit 130, one line, nothing new written."""

import os
import signal
import subprocess
import sys
import time

import yaml

from tests.conftest import PROBLEMS, ROOT

SOLVING = "iter    objective"  # IPOPT's iteration header (shown with -v)


def slow_problem(folder, name):
    """ye2023 with enough crank nodes that one start takes about a second or more."""
    data = yaml.safe_load((PROBLEMS / "ye2023.yaml").read_text())
    data["name"] = name
    data["solver"].update(nodes=600, starts=8, max_iter=3000)
    f = folder / f"{name}.yaml"
    f.write_text(yaml.safe_dump(data))
    return f


def interrupt_mid_solve(args, timeout=120):
    """Start `optdesign -v ARGS`, send SIGINT once IPOPT iterates; (rc, stderr)."""
    p = subprocess.Popen([sys.executable, "-u", "-m", "optdesign.cli", "-v", *args], cwd=ROOT,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        for line in p.stdout:
            if SOLVING in line:
                time.sleep(0.2)  # inside the first solve, which lasts about a second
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
