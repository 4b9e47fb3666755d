"""Ctrl-C during the imports, or just after the result line: exit 130 (or the
result's own exit) and at most one line, never a traceback or "Exception
ignored in atexit" (issue 27's leftovers). Real processes and signals."""

import os
import signal
import subprocess
import sys
import time

import pytest

from tests.conftest import PROBLEMS

ROOT = PROBLEMS.parent


def start(args):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen([sys.executable, "-m", "optdesign", *args], cwd=ROOT, env=env, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)


@pytest.mark.slow
@pytest.mark.parametrize("after_s", [0.4, 0.8, 1.6])
def test_ctrl_c_during_the_imports_is_one_line(tmp_path, after_s):
    # a 12-point sweep (about 6 s): one point's loads can end before 1.6 s on a quiet machine
    p = start(["loads", str(PROBLEMS / "ye2023.yaml"), "--sweep-frequency", "5:15:12", "-o", str(tmp_path / "out")])
    time.sleep(after_s)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert p.returncode in (130, -signal.SIGINT), (p.returncode, err)
    assert "Traceback" not in err and len(err.strip().splitlines()) <= 1, err
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_ctrl_c_just_after_the_result_line_is_no_traceback(tmp_path):
    p = start(["simulate", str(PROBLEMS / "ye2023.yaml"), "-o", str(tmp_path / "out")])
    line = p.stdout.readline()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert "stroke" in line
    assert "Traceback" not in err and "Exception ignored" not in err and len(err.strip().splitlines()) <= 1, err
    assert p.returncode in (0, 130), (p.returncode, err)
    assert (tmp_path / "out" / "summary.json").is_file()


def test_main_turns_a_ctrl_c_in_its_imports_into_one_line(monkeypatch, capsys):
    """The quick tier's check of the guard: a KeyboardInterrupt before any stage runs (the imports)."""
    import optdesign.cli as cli

    def importing(argv, noted):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "_main", importing)
    assert cli.main(["simulate", "x.yaml"]) == 130
    err = capsys.readouterr().err
    assert err == "optdesign: interrupted; nothing written, the old results are unchanged\n", err
