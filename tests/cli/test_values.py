"""The CLI's files carry the model's numbers, not only the right names."""

import json
from pathlib import Path

import numpy as np
import pytest

from optdesign import precision
from optdesign.cli import main
from optdesign.model import Design, simulate
from optdesign.model.sweep import fit_line, sweep

YE = Path(__file__).resolve().parents[2] / "problems" / "ye2023.yaml"
TABLE2 = Design(1.7, 1.2, 1.9, 10.15, 34.7)


def test_simulate_summary_has_the_library_figures_of_table2(tmp_path):
    out = tmp_path / "s"
    assert main(["simulate", str(YE), "--points", "720", "-o", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    k = simulate(TABLE2, 720)
    assert s["stroke_left_deg"] == precision.rounded(np.degrees(k.stroke_left), "deg")  # as docs/outputs.md states
    assert s["stuck_slack_peak_um"] == precision.rounded(1e3 * k.stuck_slack_peak, "um")
    # And the figures themselves (README, closing note of issue 2): 159.338 deg,
    # 269.2 um, extremes at 173.03 and 353.12 deg of crank.
    assert s["stroke_left_deg"] == pytest.approx(159.338, abs=5e-4)
    assert s["stuck_slack_peak_um"] == pytest.approx(269.2, abs=0.05)
    assert s["extreme_crank_deg"] == pytest.approx([173.03, 353.12], abs=5e-3)


def test_sweep_k_r_fit_is_the_library_fit_and_near_eq14(tmp_path):
    """Sibling of tests/cli/test_simulate_cli.py::test_sweep_k_r_writes_fit,
    which only checks 111 < K < 114. Table 2's design (r3 = 1.9, not the
    1.785 Eq. 14 was fitted at) gives K = 112.316 and B = 0.211 deg today:
    0.18 and 0.089 deg from Eq. 14's 112.5 and 0.3; tolerances 3x those."""
    out = tmp_path / "s"
    assert main(["sweep", str(YE), "--param", "k_r", "--values", "1:2:11", "-o", str(out)]) == 0
    fit = json.loads((out / "fit.json").read_text())
    kr = np.linspace(1.0, 2.0, 11)
    lib = fit_line(kr, np.degrees(sweep(TABLE2, "k_r", kr).stroke_left))
    assert fit["K"] == precision.rounded(lib["K"]) and fit["B"] == precision.rounded(lib["B"])  # 8 digits
    assert fit["K"] == pytest.approx(112.5, abs=0.55)
    assert fit["B"] == pytest.approx(0.3, abs=0.27)
