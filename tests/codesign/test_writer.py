"""The co-design's folder: what a machine shop and the report read."""

import json

import numpy as np
import pytest

from optdesign import precision
from optdesign.cam.simulate import simulate_cam
from optdesign.codesign import CodesignResult, Route
from optdesign.design.yield_ import cam_monte_carlo
from optdesign.geometry.support import FourierSupport
from optdesign.model import Design
from optdesign.output import OutputDir
from optdesign.problem.load import parse_problem
from optdesign.report.codesign_report import write_codesign
from tests.conftest import TABLE2

A = np.array([1.2, -0.03, 0.012, 0.05, -0.01, -0.0015, -0.001])
B = np.array([0.0, 0.013, 0.06, -0.022, -0.0055, -0.01, 0.0027])


def route(pr, name, profile):
    design = Design(**TABLE2)
    k = simulate_cam(profile, design, 720)
    return Route(name, design, profile, 1e3 * k.stuck_slack_peak, float(np.degrees(k.stroke_left)),
                 cam_monte_carlo(pr, profile, design, 200), nominal=k)


@pytest.mark.slow
def test_write_codesign_files(tmp_path):
    pr = parse_problem({"name": "t", "design": dict(TABLE2), "stroke": {"target_deg": 160.0, "tolerance_deg": 1.0},
                        "wing": {"redundancy": 0.85}})
    cam, circle = route(pr, "codesign", FourierSupport(A, B)), route(pr, "sequential", FourierSupport.circle(1.2, 6))
    why = "t: the cam transcription did not converge (IPOPT Maximum_Iterations_Exceeded)"
    result = CodesignResult(pr, cam, circle, None, {"success": True}, False, article_failed=why)
    with OutputDir(tmp_path / "codesign") as out:
        write_codesign(result, out)
    folder = tmp_path / "codesign"
    rec = json.loads((folder / "codesign.json").read_text())
    assert rec["article"] is None and rec["article_failed"] == why  # a missing route says why
    assert rec["target_yield"] == pr.tolerances.target_yield
    assert rec["meets_target"] == (rec["yield"]["yield"] >= pr.tolerances.target_yield)
    for key in ("design", "support_function", "yield", "stuck_slack_um", "sequential", "article"):
        assert key in rec
    assert set(rec["stuck_slack_um"]) == {"nominal", "p50", "p95", "p99"}
    assert rec["stuck_slack_um"]["p50"] <= rec["stuck_slack_um"]["p95"] <= rec["stuck_slack_um"]["p99"]
    assert {"yield", "interval_95"} <= set(rec["yield"]) and rec["sequential"]["design"]["r1"] == 1.2
    # the record's figures are the judges', not restated: the forward simulator's nominal
    # peak, the Monte Carlo's yield, and the percentiles of its builds' peaks
    for got, r in ((rec, cam), (rec["sequential"], circle)):
        assert got["stuck_slack_um"]["nominal"] == precision.rounded(r.nominal_um, "um")  # as written
        assert got["yield"]["yield"] == r.mc.value
        peaks = r.mc.builds.peak_um
        for q in (50, 95, 99):
            assert got["stuck_slack_um"][f"p{q}"] == precision.rounded(np.nanpercentile(peaks, q), "um")
    xy = np.loadtxt(folder / "profile.csv", delimiter=",", skiprows=1)
    area = 0.5 * np.sum(xy[:, 0] * np.roll(xy[:, 1], -1) - np.roll(xy[:, 0], -1) * xy[:, 1])
    assert xy.shape[0] >= 720 and area > 0  # counter-clockwise
    # the outline is the record's support function at the left roller's crank-0 pose
    # (the file's stated pose): its support value along a world normal phi is h(phi - pose)
    prof = FourierSupport(rec["support_function"]["a"], rec["support_function"]["b"])
    pose = simulate_cam(prof, Design(**rec["design"]), 720).theta_left[0]
    for phi in (0.3, 2.0, 4.5):
        assert np.max(xy @ [np.cos(phi), np.sin(phi)]) == pytest.approx(float(prof.h(phi - pose)), abs=1e-5)
    seq = np.loadtxt(folder / "sequential" / "profile.csv", delimiter=",", skiprows=1)
    assert np.allclose(np.hypot(seq[:, 0], seq[:, 1]), 1.2, atol=1e-9)  # the circle, whatever its pose
    for f in ("profile.dxf", "profile.svg", "codesign.pdf"):
        assert (folder / f).stat().st_size > 0
