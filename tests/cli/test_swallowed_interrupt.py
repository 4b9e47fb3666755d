"""A Ctrl-C that a library catches still stops the command: CasADi turns a
KeyboardInterrupt raised inside a Function call into a RuntimeError, which a
caller may take for a failed evaluation (seen as a missed Ctrl-C in the design
search, and run-all going on to exit 0). Once noted, no folder is committed."""

import os
import signal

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
