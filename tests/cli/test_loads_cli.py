import csv
import json
from pathlib import Path

import numpy as np
import pytest

from optdesign.cli import main
from tests.conftest import problem_file

ROOT = Path(__file__).resolve().parents[2]
YE = ROOT / "problems" / "ye2023.yaml"
COLUMNS = ["alpha_deg", "time_s", "beta_deg", "tension_left_N", "tension_right_N",
           "crank_torque_Nmm", "current_mA", "power_mW", "bearing_load_N", "axle_load_left_N", "axle_load_right_N"]
SUMMARY = ("tension_peak_N", "tension_rms_N", "crank_torque_peak_Nmm", "crank_torque_rms_Nmm",
           "current_rms_mA", "power_mean_mW", "frequency_hz", "stroke_loaded_deg",
           "stroke_kinematic_deg", "slack_fraction")


@pytest.mark.slow
def test_loads_writes_its_files_and_two_runs_agree(tmp_path):
    for name in ("a", "b"):
        assert main(["loads", str(YE), "--voltage", "2.0", "-o", str(tmp_path / name)]) == 0
    out = tmp_path / "a"
    with open(out / "loads.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == COLUMNS and len(rows) == 360
    s = json.loads((out / "summary.json").read_text())
    for key in SUMMARY:
        assert isinstance(s[key], float), key
    assert 0 <= s["slack_fraction"] <= 1
    assert s["parameters"]["voltage_V"] == 2.0 and s["parameters"]["drive"] == "voltage"
    # the summary's RMS current is the time-weighted RMS of the CSV's column
    t = np.array([float(r["time_s"]) for r in rows])
    i = np.array([float(r["current_mA"]) for r in rows])
    dt = np.diff(np.append(t, 1.0 / s["frequency_hz"]))
    assert np.sqrt(np.sum(i * i * dt) / np.sum(dt)) == pytest.approx(s["current_rms_mA"], rel=2e-3)
    assert s["judge"]["beta_max_diff_deg"] < 0.1 and s["judge"]["tension_max_diff_of_peak"] < 0.01
    assert (out / "loads.pdf").read_bytes()[:5] == b"%PDF-"
    for f in ("loads.csv", "summary.json", "loads.pdf"):
        assert (out / f).read_bytes() == (tmp_path / "b" / f).read_bytes(), f


@pytest.mark.slow
def test_frequency_sweep_writes_sweep_files(tmp_path):
    out = tmp_path / "s"
    assert main(["loads", str(YE), "--sweep-frequency", "6:12:3", "-o", str(out)]) == 0
    with open(out / "sweep.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert [float(r["frequency_hz"]) for r in rows] == pytest.approx([6.0, 9.0, 12.0], rel=1e-9)
    assert (out / "sweep.pdf").read_bytes()[:5] == b"%PDF-"


@pytest.mark.parametrize("args, words", [
    (["--frequency", "-3"], "--frequency"),
    (["--sweep-frequency", "5:x:3"], "--sweep-frequency"),
    (["--sweep-frequency", "0:10:3"], "--sweep-frequency"),
])
def test_bad_loads_options_exit_2_with_one_line(tmp_path, capsys, args, words):
    assert main(["loads", str(YE), "-o", str(tmp_path / "x"), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert words in err and "\n" not in err
    assert not (tmp_path / "x").exists()


def test_bad_loads_section_names_the_field(tmp_path, capsys):
    p = problem_file(tmp_path, "bad", **{"loads.motor.gear_ratio": -4})
    assert main(["loads", str(p), "-o", str(tmp_path / "x")]) == 2
    assert "loads.motor.gear_ratio" in capsys.readouterr().err


@pytest.mark.parametrize("command", ["loads", "animate"])
def test_a_bad_output_path_is_refused_before_any_work(tmp_path, capsys, monkeypatch, command):
    """loads and animate computed first and checked -o afterwards."""
    import optdesign.pipeline as pipeline

    def no_work(*a, **k):
        raise AssertionError("work began before the output path was checked")

    monkeypatch.setattr(pipeline, "loads", no_work)
    monkeypatch.setattr(pipeline.Study, "design", no_work)
    afile = tmp_path / "afile"
    afile.write_text("x")
    assert main([command, str(YE), "-o", str(afile)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "afile" in err[0]



@pytest.mark.slow
def test_a_sweep_point_beyond_the_judge_is_written_marked_and_exits_3(tmp_path, monkeypatch, capsys):
    """Every point is written; the one whose judge disagrees (made to here: the 9 Hz point, whose
    turn lasts 0.11 s) has judged_ok 0, failure.json names it, and the command exits 3 naming it."""
    from optdesign.loads import run

    real = run.judge_failure
    monkeypatch.setattr(run, "judge_failure",
                        lambda j: "0.5 deg of beta (limit 0.1 deg)" if j.time[-1] < 0.13 else real(j))
    out = tmp_path / "s"
    assert main(["loads", str(YE), "--sweep-frequency", "6:9:2", "-o", str(out)]) == 3
    err = capsys.readouterr().err
    assert "at 1 of 2 sweep frequencies" in err and "9 Hz: 0.5 deg of beta" in err
    with open(out / "sweep.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert [int(float(r["judged_ok"])) for r in rows] == [1, 0]
    f = json.loads((out / "failure.json").read_text())
    assert f["frequencies_hz"] == [9.0] and "9 Hz" in f["message"]
    assert (out / "sweep.pdf").read_bytes()[:5] == b"%PDF-"


@pytest.mark.slow  # two cam syntheses in real commands; the quick tier: the next test
def test_loads_on_the_cam_refuses_the_cam_that_cam_refuses(tmp_path, capsys):
    """One cam for every caller (issue 25): a cam whose judged stroke misses
    cam.stroke_tolerance_deg (16 nodes, 0.02 deg: the judge sees 0.108 deg
    beyond it) is exit 3 for `cam`, and for `loads --roller cam` too, with the
    same verdict, before any loads are solved."""
    p = problem_file(tmp_path, "p16", **{"cam.nodes": 16, "cam.harmonics": 3, "cam.march_steps": 90,
                                         "cam.stroke_tolerance_deg": 0.02})
    assert main(["cam", str(p), "--design", "baseline", "-o", str(tmp_path / "c")]) == 3
    refused = capsys.readouterr().err
    assert "the cam's judged stroke" in refused and "cam.stroke_tolerance_deg" in refused
    assert main(["loads", str(p), "--design", "baseline", "--roller", "cam", "-o", str(tmp_path / "l")]) == 3
    err = capsys.readouterr().err
    verdict = refused.split("p16: ", 1)[1].split(" (details")[0]
    assert verdict in err, err
    assert json.loads((tmp_path / "l" / "failure.json").read_text())["success"] is False
    assert not (tmp_path / "l" / "loads.csv").exists()


def test_every_caller_of_the_cam_gets_the_cam_stages_verdict(ye2023, monkeypatch):
    """loads, animate and codesign on a cam take the Study's cam: the cam
    stage's transcription (cam.run.transcribe, where the stroke verdict is), whose refusal (SolveFailed)
    they pass on."""
    import optdesign.cam.run as cam_run
    from optdesign.errors import SolveFailed
    from optdesign.pipeline import Study

    made = []

    def refused(*a, **k):
        made.append(1)
        raise SolveFailed("ye2023: the cam's judged stroke misses (stubbed)")

    monkeypatch.setattr(cam_run, "transcribe", refused)
    study = Study(ye2023)
    for call in (lambda: study.cam("baseline"), lambda: study.loads("baseline", "cam"),
                 lambda: study.animation("baseline", "cam")):
        with pytest.raises(SolveFailed, match="judged stroke misses"):
            call()
    assert len(made) == 3  # a refusal is not kept: each caller asks the cam stage itself


def test_a_loaded_cam_sweep_runs_on_the_cam_stages_cam(tmp_path, monkeypatch):
    """`loads --roller cam --sweep-frequency` under stroke.judged: loaded sweeps
    the Study's cam: the cam stage's, re-targeted to centre the loaded stroke
    (design.loaded.cam_in_band), not a transcription at the circle's stroke."""
    from types import SimpleNamespace

    import optdesign.cam.run as cam_run
    import optdesign.design.loaded as loaded
    from optdesign.errors import SolveFailed
    from optdesign.loads import run

    flight = ROOT / "problems" / "ye2023-flight.yaml"
    cam = SimpleNamespace(solution=SimpleNamespace(profile="in-band profile"), design="its design",
                          transcription=SimpleNamespace(L=35.0))
    made, swept = [], []
    monkeypatch.setattr(loaded, "cam_in_band", lambda *a, **k: made.append(a) or cam)
    monkeypatch.setattr(cam_run, "transcribe", lambda *a, **k: pytest.fail("a cam at the circle's stroke"))
    monkeypatch.setattr(run, "CamRoller", lambda *a: ("roller", *a))

    def sweep(problem, rol, freqs, which="baseline"):
        swept.append((rol, list(freqs)))
        raise SolveFailed("stubbed sweep")

    monkeypatch.setattr(run, "sweep_frequency", sweep)
    assert main(["loads", str(flight), "--design", "baseline", "--roller", "cam", "--sweep-frequency", "8:12:3",
                 "-o", str(tmp_path / "l")]) == 3
    assert len(made) == 1 and swept == [(("roller", "in-band profile", "its design", 35.0), [8.0, 10.0, 12.0])]
