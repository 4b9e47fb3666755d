import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

from optdesign.cli import main

ROOT = Path(__file__).resolve().parents[2]
YE = ROOT / "problems" / "ye2023.yaml"



def test_simulate_writes_the_three_files(tmp_path, capsys):
    out = tmp_path / "ye"
    assert main(["simulate", str(YE), "-o", str(out)]) == 0
    with open(out / "kinematics.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 3600
    assert list(rows[0]) == [
        "alpha_deg", "theta_left_deg", "theta_right_deg", "flap_left_deg",
        "flap_right_deg", "mismatch_deg", "stuck_slack_um",
    ]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["design"] == {"r0": 1.7, "r1": 1.2, "r3": 1.9, "d": 10.15, "L": 34.7}
    for key in ("stroke_left_deg", "stroke_right_deg", "mismatch_ptp_deg", "stuck_slack_peak_um"):
        assert isinstance(summary[key], float)
    assert len(summary["extreme_crank_deg"]) == 2
    assert all(0 <= a < 360 for a in summary["extreme_crank_deg"])
    assert (out / "kinematics.pdf").read_bytes()[:5] == b"%PDF-"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ye"]  # no staging left behind


def test_set_and_points_options(tmp_path):
    out = tmp_path / "o"
    assert main(["simulate", str(YE), "--set", "r0=1.285", "--set", "d=12", "--points", "360", "-o", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["design"]["r0"] == 1.285 and summary["design"]["d"] == 12.0
    assert summary["points"] == 360


def test_two_runs_give_identical_bytes(tmp_path):
    for name in ("a", "b"):
        assert main(["simulate", str(YE), "-o", str(tmp_path / name)]) == 0
    for f in ("kinematics.csv", "kinematics.pdf", "summary.json"):
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes(), f


@pytest.mark.parametrize(
    "args,message",
    [
        (["--set", "d=4"], r"r0 \+ r3 \+ r1 = 4.8 mm >= d = 4 mm"),
        (["--set", "r0=8"], r"--set r0: baseline 8 lies outside bounds.r0 \[0.5, 3.75\]"),
        (["--set", "L=20"], "string too short"),
        (["--set", "r1=-1"], "r1: Input should be greater than or equal to 0.000001"),
        (["--set", "x=1"], "--set 'x=1': expected NAME=VALUE"),
        (["--set", "r0=abc"], "is not a number"),
        (["--set", "r0=1.8", "--set", "r0=1.9"], "--set r0: given twice"),
        (["--points", "3"], "--points: must be between 8 and 100000, got 3"),
    ],
)
def test_bad_input_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys, args, message):
    out = tmp_path / "o"
    assert main(["simulate", str(YE), "-o", str(out), *args]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert err.startswith("optdesign: error: ")
    assert __import__("re").search(message, err), err
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("args", [["simulate", str(YE), "--points", "abc"], ["simulate"], ["nosuch"],
                                  ["simulate", str(YE), "--results", ""], ["run-all", ".", "--results", ""]])
def test_usage_errors_are_one_line_exit_2(tmp_path, monkeypatch, capsys, args):
    monkeypatch.chdir(tmp_path)  # were `--results ""` accepted, it would write here
    with pytest.raises(SystemExit) as stop:
        main(args)
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and err.startswith("optdesign: error: "), err
    assert list(tmp_path.iterdir()) == []


def test_failed_run_leaves_earlier_results_intact(tmp_path, monkeypatch):
    out = tmp_path / "o"
    assert main(["simulate", str(YE), "-o", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    import optdesign.report.kinematics as kin

    def broken(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(kin, "plot_kinematics_page", broken)
    assert main(["simulate", str(YE), "--set", "r0=1.0", "-o", str(out)]) == 130
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o"]


@pytest.mark.slow
def test_console_script_prints_no_traceback(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\ndesign: {r0: 1, r1: 1, r3: 1, d: 2, L: 30}\n")
    proc = subprocess.run(
        [sys.executable, "-m", "optdesign.cli", "simulate", str(bad), "-o", str(tmp_path / "o")],
        capture_output=True, text=True,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert proc.stderr.count("\n") == 1 and str(bad) in proc.stderr
    assert "touch or overlap" in proc.stderr


def test_sweep_k_r_writes_fit(tmp_path):
    out = tmp_path / "s"
    assert main(["sweep", str(YE), "--param", "k_r", "--values", "1:2:11", "-o", str(out)]) == 0
    fit = json.loads((out / "fit.json").read_text())
    assert set(fit) == {"K", "B", "rmse_deg", "range"}
    assert fit["range"] == [1.0, 2.0]
    assert 111 < fit["K"] < 114
    with open(out / "sweep.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 11 and "stroke_left_deg" in rows[0]
    assert (out / "sweep.pdf").exists()


def test_sweep_of_a_plain_parameter_has_no_fit(tmp_path):
    out = tmp_path / "s"
    assert main(["sweep", str(YE), "--param", "r3", "--values", "0:2:5", "-o", str(out)]) == 0
    assert not (out / "fit.json").exists()


@pytest.mark.parametrize(
    "values,message",
    [("1:2", "expected START:STOP:COUNT"), ("1:2:1", "COUNT: must be between 2 and 1000, got 1"),
     ("a:b:c", "expected"), ("1:1:3", "START != STOP")],
)
def test_sweep_bad_values(tmp_path, capsys, values, message):
    assert main(["sweep", str(YE), "--param", "d", "--values", values, "-o", str(tmp_path / "s")]) == 2
    assert message in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_sweep_bad_points(tmp_path, capsys):
    assert main(["sweep", str(YE), "--param", "d", "--values", "9:11:3", "--points", "2", "-o", str(tmp_path / "s")]) == 2
    assert "--points: must be between 8 and 3600, got 2" in capsys.readouterr().err


def test_sweep_into_impossible_geometry_names_the_value(tmp_path, capsys):
    assert main(["sweep", str(YE), "--param", "d", "--values", "4:10:4", "-o", str(tmp_path / "s")]) == 2
    assert "d = 4: roller and bearing circles touch or overlap" in capsys.readouterr().err
