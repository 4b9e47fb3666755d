import csv
import json

import ezdxf
import numpy as np
import pytest

from optdesign.cam.smoothing import certify
from optdesign.cli import main
from tests.conftest import FAST_CAM, assert_same_outputs, minimal_file, problem_file


@pytest.fixture(scope="module")
def cam_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cam")
    f = problem_file(tmp, **FAST_CAM)
    out = tmp / "out"
    assert main(["cam", str(f), "--design", "baseline", "-o", str(out)]) == 0
    return tmp, f, out


@pytest.mark.slow
def test_profile_csv_is_a_closed_ccw_outline_of_at_least_720_points(cam_run):
    _, _, out = cam_run
    with open(out / "profile.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["x_mm", "y_mm"]
    x = np.array([float(r["x_mm"]) for r in rows])
    y = np.array([float(r["y_mm"]) for r in rows])
    assert x.size >= 720
    assert np.hypot(x[0] - x[-1], y[0] - y[-1]) > 0  # first point not repeated
    area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    assert area > 0  # counter-clockwise
    assert certify(x, y).convex
    assert 0.6 - 1e-9 <= np.hypot(x, y).min() and np.hypot(x, y).max() <= 1.8 + 1e-6


@pytest.mark.slow
def test_dxf_round_trips_and_passes_audit(cam_run):
    _, _, out = cam_run
    doc = ezdxf.readfile(out / "profile.dxf")
    assert doc.dxfversion == "AC1015"  # R2000
    assert doc.units == ezdxf.units.MM
    auditor = doc.audit()
    assert not auditor.has_errors
    polys = list(doc.modelspace().query("LWPOLYLINE"))
    assert len(polys) == 1 and polys[0].closed
    pts = np.array([p[:2] for p in polys[0].get_points()])
    with open(out / "profile.csv") as fh:
        rows = np.array([[float(v) for v in r] for r in list(csv.reader(fh))[1:]])
    np.testing.assert_allclose(pts, rows, atol=1e-9)


@pytest.mark.slow
def test_summary_names_the_three_peaks_judged_by_the_simulator(cam_run):
    _, _, out = cam_run
    s = json.loads((out / "summary.json").read_text())
    assert set(s["stuck_slack_peak_um"]) == {"circle", "march", "transcription"}
    assert set(s["stroke_deg"]) >= {"circle", "cam"}
    assert s["stuck_slack_peak_um"]["transcription"] < s["stuck_slack_peak_um"]["circle"]
    assert s["solver"]["success"] is True and s["nodes"] == 72
    assert s["min_radius_of_curvature_mm"] >= 0.3 * (1 - 1e-3)
    assert (out / "cam.pdf").read_bytes()[:5] == b"%PDF-"


@pytest.mark.parametrize(
    "text,message",
    [
        ("alpha,flap\n0,1\n", "header must be 'alpha_deg,flap_deg'"),
        ("alpha_deg,flap_deg\n" + "".join(f"{a},{np.cos(np.radians(a))}\n" for a in range(0, 360, 30)), "at least 16 are needed"),
        ("alpha_deg,flap_deg\n" + "".join(f"{a},{a / 10}\n" for a in range(0, 360, 10)), "not periodic"),
        ("alpha_deg,flap_deg\n" + "".join(f"{a},0\n" for a in range(0, 200, 10)), "must cover one turn"),
        ("alpha_deg,flap_deg\n0,x\n", "waveform: could not convert"),
        ("alpha_deg,flap_deg\n" + "".join(f"{a},0\n" for a in [0, 20, 10] + list(range(30, 360, 10))), "must increase strictly"),
    ],
)
def test_bad_waveform_gets_one_line_exit_2_and_writes_nothing(tmp_path, capsys, text, message):
    f = problem_file(tmp_path)
    w = tmp_path / "w.csv"
    w.write_text(text)
    out = tmp_path / "out"
    assert main(["cam", str(f), "--waveform", str(w), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err, err
    assert not out.exists()


@pytest.mark.parametrize(
    "changes,message",
    [
        ({"cam.max_radius": 0.5, "cam.min_radius": 0.4}, "cam: envelope [0.4, 0.5] mm does not hold the roller"),
        ({"cam.max_radius": 0.6, "cam.min_radius": 0.6}, "envelope too small for any profile"),
        ({"cam.max_radius": 9.0}, "cam.max_radius: 9 mm reaches the bearing"),
        ({"cam.nodes": 61}, "cam.nodes: Input should be a multiple of 2"),  # the schema states it (multipleOf)
    ],
)
def test_envelope_too_small_gets_one_line_exit_2(tmp_path, capsys, changes, message):
    f = problem_file(tmp_path, **changes)
    out = tmp_path / "out"
    assert main(["cam", str(f), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err, err
    assert err.startswith(f"optdesign: error: {f}: ")
    assert not out.exists()


@pytest.mark.slow
def test_two_cam_runs_give_identical_bytes(cam_run, tmp_path):
    _, f, out = cam_run
    again = tmp_path / "again"
    assert main(["cam", str(f), "--design", "baseline", "-o", str(again)]) == 0
    assert_same_outputs(out, again)


def test_simulate_and_sweep_accept_a_file_with_only_name_and_design(tmp_path):
    f = minimal_file(tmp_path, name="min.yaml")
    assert main(["simulate", str(f), "--points", "360", "-o", str(tmp_path / "s")]) == 0
    assert main(["sweep", str(f), "--param", "r3", "--values", "1:2:3", "-o", str(tmp_path / "w")]) == 0


@pytest.mark.slow
def test_cam_accepts_a_file_with_only_name_and_design(tmp_path):
    f = minimal_file(tmp_path, name="min.yaml")
    assert main(["cam", str(f), "--nodes", "48", "-o", str(tmp_path / "c")]) == 0
    assert json.loads((tmp_path / "c" / "summary.json").read_text())["nodes"] == 48
