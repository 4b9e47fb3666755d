"""The public API: what a notebook imports, and the quickstart that uses it."""

import os
import subprocess
import sys

import pytest

from tests.conftest import ROOT

pytestmark = pytest.mark.slow  # fresh interpreters


def fresh(code: str) -> str:
    """What a fresh interpreter running ``code`` prints."""
    return subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True).stdout


def test_importing_optdesign_and_its_api_leaves_pyplot_unimported():
    code = ("import sys, optdesign as od\n"
            "[getattr(od, n) for n in od.__all__]\n"
            "import optdesign.cli, optdesign.report.design_report, optdesign.report.cam_report\n"
            "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'\n"
            "print(sorted(n for n in od.__all__))\n")
    out = fresh(code)
    for name in ("load_problem", "Design", "simulate", "sweep", "optimize", "synthesise_cam"):
        assert f"'{name}'" in out


def test_the_cli_and_the_pipeline_load_without_cvxpy_or_scipys_solvers():
    """They take 1-2 s to import; the CLI answers --help or a bad file
    in a fraction of that (and every command, and each run-all worker, starts faster)."""
    code = ("import sys\n"
            "from optdesign.cli import build_parser\n"
            "build_parser()\n"
            "import optdesign.pipeline, optdesign.report.stages, optdesign.cam.waveform, optdesign.loads.run\n"
            "print(sorted({'cvxpy', 'scipy.optimize', 'scipy.integrate', 'scipy.stats'} & set(sys.modules)))\n")
    out = fresh(code)
    assert out.strip() == "[]", out


def test_quickstart_runs_and_is_in_jupytext_percent_format(tmp_path):
    script = ROOT / "examples" / "quickstart.py"
    text = script.read_text()
    assert "format_name: percent" in text and text.count("# %%") >= 5
    run = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
                         env={**os.environ, "QUICK": "1", "MPLBACKEND": "Agg"}, timeout=600)
    assert run.returncode == 0, run.stderr
    assert "peak stuck/slack" in run.stdout and "transcription" in run.stdout
    assert list(tmp_path.iterdir()) == []  # the API writes nothing unless asked
