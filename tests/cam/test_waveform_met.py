"""--waveform says whether the waveform was met: the forward simulator's
tracking error (peak and RMS, degrees) in summary.json and cam.pdf, and
exit 3 beyond cam.waveform_tolerance_deg (or --waveform-tolerance)."""

import json

import numpy as np
import pytest

from optdesign.cam.simulate import simulate_cam
from optdesign.cam.waveform import tracking
from optdesign.cli import main
from optdesign.geometry.support import FourierSupport
from optdesign.model import Design

from ..conftest import TABLE2

ALPHA = np.arange(0, 360, 2.0)


@pytest.fixture(scope="module", autouse=True)
def one_study_per_problem():
    """The module's CLI runs share one od.Study per problem text (as a process that
    keeps its Study would): the tolerance override re-judges the flat run's cam, not a new one."""
    from optdesign.pipeline import stages

    studies, made = {}, stages.Study

    def study(problem):
        key = problem.model_dump_json()
        if key not in studies:
            studies[key] = made(problem)
        return studies[key]

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(stages, "Study", study)
        yield


def _csv(path, flap_deg):
    path.write_text("alpha_deg,flap_deg\n" + "".join(f"{a:g},{f:.9f}\n" for a, f in zip(ALPHA, flap_deg)))
    return path


def _run(small, name, flap_deg, *extra):
    tmp, f = small
    out = tmp / f"out-{name}-{len(extra)}"
    code = main(["cam", str(f), "--waveform", str(_csv(tmp / f"{name}.csv", flap_deg)), "-o", str(out), *extra])
    return code, out


@pytest.mark.slow  # a full cam synthesis (transcription, march, judge), tens of seconds
@pytest.mark.parametrize("name, flap_deg", [("flat", 0 * ALPHA), ("sine80", 40 * np.sin(np.radians(ALPHA)))])
def test_an_unreachable_waveform_exits_3_and_says_by_how_much(small, capsys, name, flap_deg):
    # Both exited 0 before, with a cam stroke of ~115 deg: the Table 2 drive
    # cannot flap 0 deg nor 80 deg. Measured peak errors: 53.4 and 72.2 deg.
    code, out = _run(small, name, flap_deg)
    assert code == 3
    err = capsys.readouterr().err
    assert "misses the prescribed waveform" in err and err.count("\n") == 1
    w = json.loads((out / "summary.json").read_text())["waveform"]
    assert w["met"] is False and w["tolerance_deg"] == 1.0
    assert w["peak_error_deg"] > 30 and w["rms_error_deg"] > 20  # 1/3 ... 1/2 of the measured
    assert w["target"]["alpha_deg"][:2] == [0.0, 5.0]  # at the 72 nodes
    np.testing.assert_allclose(w["target"]["flap_deg"], np.interp(np.arange(0, 360, 5.0), ALPHA, flap_deg),
                               rtol=0, atol=5e-7)  # written at 1e-6 deg
    assert (out / "cam.pdf").stat().st_size > 0


@pytest.mark.slow  # a full cam synthesis (transcription, march, judge), tens of seconds
def test_the_circles_own_waveform_is_met(small):
    circle = simulate_cam(FourierSupport.circle(1.2), Design(**TABLE2), ALPHA.size)
    code, out = _run(small, "circle", np.degrees(circle.flap_left))
    assert code == 0
    w = json.loads((out / "summary.json").read_text())["waveform"]
    # measured 0.078 deg peak (3 harmonics, the CSV's 2 deg steps); 3x
    assert w["met"] is True and w["peak_error_deg"] < 0.25
    assert w["rms_error_deg"] <= w["peak_error_deg"]
    # the cam's outline also as profile.svg: the same points as profile.csv
    from ..report.test_profile_svg import read_svg

    _, sx, sy = read_svg(out / "profile.svg")
    csv = np.loadtxt(out / "profile.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(np.column_stack([sx, sy]), csv, rtol=0, atol=1e-6)  # 6 decimals written


@pytest.mark.slow  # a full cam synthesis (transcription, march, judge), tens of seconds
def test_the_option_overrides_the_schema_tolerance(small, capsys):
    # the flat waveform misses by 53 deg: exit 3 at the schema's 1 deg (the test above), 0 at 90;
    # after that test, the same cam (one Study), so only the verdict can differ
    code, out = _run(small, "flat", 0 * ALPHA, "--waveform-tolerance", "90")
    assert code == 0, capsys.readouterr().err
    assert json.loads((out / "summary.json").read_text())["waveform"]["tolerance_deg"] == 90.0


@pytest.mark.parametrize("value", ["0", "-1", "181"])
def test_a_bad_tolerance_option_exits_2_before_any_work(small, capsys, value):
    tmp, f = small
    assert main(["cam", str(f), "--waveform-tolerance", value, "-o", str(tmp / "bad")]) == 2
    assert "--waveform-tolerance" in capsys.readouterr().err
    assert not (tmp / "bad").exists()




def test_tracking_error_is_taken_at_the_best_offset():
    a = np.linspace(0, 2 * np.pi, 360, endpoint=False)
    target = 0.5 * np.sin(a)
    sim = np.linspace(0, 2 * np.pi, 3600, endpoint=False)
    flap = 0.5 * np.sin(sim) + 0.2 + 0.01 * np.sin(3 * sim)  # an offset (free) and a ripple (error)
    t = tracking(a, target, sim, flap, 1.0)
    # linear interpolation of the 1-degree target errs by <= h^2/8 max|f''| = 1.9e-5 rad = 0.0011 deg
    assert t.peak_deg == pytest.approx(np.degrees(0.01), rel=0, abs=2e-3)
    assert t.rms_deg == pytest.approx(np.degrees(0.01) / np.sqrt(2), rel=0, abs=2e-3)
    assert t.offset == pytest.approx(0.2, abs=1e-4)
    assert t.met


def test_the_stated_default_tolerance_is_one_degree():
    from optdesign.problem.schema import Cam

    assert Cam().waveform_tolerance_deg == 1.0  # README and the schema's description say 1
