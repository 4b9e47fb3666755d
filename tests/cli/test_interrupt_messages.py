"""Ctrl-C gives exit 130 and one line that says what is on disk (issue 16,
defects 5 and 9), checked in-process; the real signals are test_ctrl_c_anywhere.py."""

import os
import signal

import yaml

import optdesign.output as output
import optdesign.pipeline as pipeline
from optdesign.cli import main
from tests.conftest import TABLE2


def problem_file(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2}))
    return f


def test_ctrl_c_inside_a_casadi_call_from_numpy_is_exit_130_without_traceback(tmp_path, capsys, monkeypatch):
    """numpy calls DM.__array__, CasADi returns with the KeyboardInterrupt set: a SystemError."""

    def interrupted(*args, **kwargs):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as exc:
            raise SystemError("<function DM.__array__> returned a result with an exception set") from exc

    monkeypatch.setattr(pipeline, "simulate", interrupted)
    out = tmp_path / "o"
    assert main(["simulate", str(problem_file(tmp_path)), "-o", str(out)]) == 130
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "interrupted" in err and "Traceback" not in err, err
    assert not out.exists()


def test_a_system_error_without_an_interrupt_is_not_hidden(tmp_path, monkeypatch):
    import pytest

    monkeypatch.setattr(pipeline, "simulate", lambda *a, **k: (_ for _ in ()).throw(SystemError("a real bug")))
    with pytest.raises(SystemError, match="a real bug"):
        main(["simulate", str(problem_file(tmp_path)), "-o", str(tmp_path / "o")])


def test_ctrl_c_during_the_commit_says_the_new_set_is_in_place(tmp_path, capsys, monkeypatch):
    """Defect 9: the commit completes first, and the message says so (not 'nothing written')."""
    f = problem_file(tmp_path)
    out = tmp_path / "o"
    assert main(["simulate", str(f), "--points", "64", "-o", str(out)]) == 0
    real = output.commit._pause

    def pause(step):
        if step == "old-moved-aside":
            os.kill(os.getpid(), signal.SIGINT)
        real(step)

    monkeypatch.setattr(output.commit, "_pause", pause)
    capsys.readouterr()
    assert main(["simulate", str(f), "--points", "64", "--set", "r0=1.6", "-o", str(out)]) == 130
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1, err
    assert "committed before the interrupt" in err and str(out) in err and "nothing written" not in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o", "p.yaml"]


def test_ctrl_c_before_any_commit_says_nothing_was_written(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(pipeline, "simulate", lambda *a, **k: (_ for _ in ()).throw(KeyboardInterrupt))
    assert main(["simulate", str(problem_file(tmp_path)), "-o", str(tmp_path / "o")]) == 130
    err = capsys.readouterr().err
    assert "nothing written" in err and len(err.strip().splitlines()) == 1, err
