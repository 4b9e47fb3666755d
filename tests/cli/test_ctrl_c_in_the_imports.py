"""A Ctrl-C that a library catches while the command's modules load still
stops the command: CasADi's module-level ``try: import threading ... except:``
caught one (loads under load: exit 0, empty stderr, the whole sweep run and
written). And a Ctrl-C while the command line's own module loads is one line."""

import os
import runpy
import signal
import sys
import types

import pytest

from optdesign import cli

LINE = "optdesign: interrupted; nothing written, the old results are unchanged\n"


def test_a_ctrl_c_a_library_caught_in_the_imports_stops_the_command(monkeypatch, capsys):
    real = cli.build_parser

    def importing():  # what casadi's bare `except:` did to a SIGINT landing in its import
        try:
            os.kill(os.getpid(), signal.SIGINT)
        except KeyboardInterrupt:
            pass
        return real()

    monkeypatch.setattr(cli, "build_parser", importing)
    assert cli.main(["schema"]) == 130
    out, err = capsys.readouterr()
    assert out == "" and err == LINE, (out, err)  # the command (the schema) did not run


def test_main_puts_the_sigint_handler_back(monkeypatch, capsys):
    before = signal.getsignal(signal.SIGINT)
    assert cli.main(["schema"]) == 0
    assert signal.getsignal(signal.SIGINT) is before


class _Interrupting(types.ModuleType):
    def __getattr__(self, name):  # a Ctrl-C while `from .cli import run` runs
        if name == "run":
            raise KeyboardInterrupt
        raise AttributeError(name)


def test_a_ctrl_c_while_the_cli_module_loads_is_one_line(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "optdesign.cli", _Interrupting("optdesign.cli"))
    with pytest.raises(SystemExit) as stop:
        runpy.run_module("optdesign", run_name="__main__")
    assert stop.value.code == 130
    assert capsys.readouterr().err == LINE
