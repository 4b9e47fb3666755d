"""Every shipped problem's strings only pull (circle and cam); the stage's
stated limits, stall message and enforced judge (issue 16 defects 7, 10, 11)."""

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

from optdesign import limits
from optdesign.errors import SolveFailed, UserError
from optdesign.loads.params import load_model
from optdesign.loads.periodic import judge, robust_collocation
from optdesign.loads.rollers import CamRoller, CircleRoller
from optdesign.loads.run import check_judge, solve_loads
from optdesign.problem import design_of, load_problem, parse_problem

PROBLEMS = sorted((Path(__file__).resolve().parents[2] / "problems").glob("*.yaml"))
NODES = 90


def tensions_and_currents(roller, m, nodes=NODES):
    p = robust_collocation(roller, m, nodes)
    assert p.success
    j = judge(roller, m, p, 2)
    return [p.series("T_left"), p.series("T_right"), j.series("T_left"), j.series("T_right")], j.series("current")


@pytest.mark.parametrize("path", PROBLEMS, ids=lambda p: p.stem)
@pytest.mark.parametrize("drive", ["frequency", pytest.param("voltage", marks=pytest.mark.slow)])
def test_shipped_circles_only_pull(path, drive):
    """Tension >= 0 in every output (NLP and judge), current >= 0 (no supply sinks it).
    The voltage drive's stiff judge takes 10-30 s a problem: slow."""
    problem = load_problem(path)
    T, i = tensions_and_currents(CircleRoller(design_of(problem)), load_model(problem, drive),
                                 NODES if drive == "frequency" else 360)
    assert min(float(t.min()) for t in T) >= 0.0
    assert i.min() >= 0.0


@pytest.mark.slow
@pytest.mark.parametrize("path", PROBLEMS, ids=lambda p: p.stem)
def test_shipped_cams_only_pull(path, shipped_study):
    study = shipped_study(path.stem)  # the session's: tests/loads/test_cam_loads.py reads ye2023's cam too
    problem = study.problem
    design, profile = study.made_cam("baseline")  # the loads stage's cam: no march made
    roller = CamRoller(profile, design, design.L)
    for drive in ("frequency", "voltage"):
        T, i = tensions_and_currents(roller, load_model(problem, drive), 360)
        assert min(float(t.min()) for t in T) >= 0.0
        assert i.min() >= 0.0


def test_a_motor_that_cannot_turn_the_crank_says_stall(ye2023):
    """loads --voltage 0.001 (issue 16; the lowest voltage limits.py allows) and 0.1 V:
    V/R is below the no-load current: one line naming the stall, not IPOPT's status."""
    for v in (0.001, 0.1):
        m = load_model(ye2023, "voltage", voltage=v)
        with pytest.raises(SolveFailed, match=rf"cannot turn the crank at {v:g} V \(stall\)"):
            solve_loads(ye2023, CircleRoller(design_of(ye2023)), m)


@pytest.mark.parametrize("kw", [{"frequency": 0.01}, {"frequency": float("nan")}, {"frequency": float("inf")},
                                {"voltage": 1e-4}, {"voltage": float("nan")}, {"frequency": 1e-9}])
def test_a_frequency_or_voltage_beyond_the_limits_is_refused(ye2023, kw):
    """Issue 16: 0.01 Hz ran past 100 s, 1e-9 Hz past 10 minutes, nan crashed: UserError first."""
    drive = "frequency" if "frequency" in kw else "voltage"
    with pytest.raises(UserError, match=r"must be (a finite number )?between"):
        load_model(ye2023, drive, **kw)


def test_the_judge_is_enforced(ye2023):
    """A judge beyond 0.1 deg of beta or 1 % of peak tension is SolveFailed naming it and its limit."""

    class J:
        beta_error_deg, tension_error = 0.2, 0.001
        x = np.array([[0.0, np.radians(170.0)]])  # a loaded stroke within the model
        alpha, series = np.zeros(2), staticmethod(lambda name: np.full(2, 1 / (2 * np.pi * 10.0)))  # 10 Hz

    with pytest.raises(SolveFailed, match=r"0.2 deg of beta \(limit 0.1 deg\)"):
        check_judge(ye2023, J)
    J.beta_error_deg, J.tension_error = 0.01, 0.02
    with pytest.raises(SolveFailed, match=r"2 % of peak tension \(limit 1 %\)"):
        check_judge(ye2023, J)
    J.tension_error = 0.005
    check_judge(ye2023, J)


def test_a_loaded_stroke_of_a_full_turn_is_beyond_the_model(ye2023):
    """The judge may agree with the NLP while the wing swings a full turn
    (near the string-wing mode): SolveFailed for one point, not judged ok in a sweep."""

    class J:
        beta_error_deg, tension_error = 0.001, 0.001
        x = np.array([[-np.radians(200.0), np.radians(160.0)]])
        alpha, series = np.zeros(2), staticmethod(lambda name: np.full(2, 1 / (2 * np.pi * 10.0)))  # 10 Hz

    with pytest.raises(SolveFailed, match=r"a loaded stroke of 360.0 deg, a full turn or more, beyond the closure"):
        check_judge(ye2023, J)
    J.x = np.array([[-np.radians(200.0), np.radians(159.9)]])
    check_judge(ye2023, J)


@pytest.mark.slow
def test_ye2023_at_62_hz_is_beyond_the_model(ye2023):
    """Found by a hostile user: 62 Hz judged fine at a 506 deg loaded stroke and exit 0."""
    with pytest.raises(SolveFailed, match=r"loaded stroke of 5\d\d\.\d deg, a full turn"):
        solve_loads(ye2023, CircleRoller(design_of(ye2023)), load_model(ye2023, frequency=62.0))


@pytest.mark.parametrize("field, limit", [
    ("loads.operating.frequency_hz", limits.LOADS_FREQUENCY),
    ("loads.operating.voltage", limits.LOADS_VOLTAGE),
    ("loads.string.stiffness", limits.STRING_STIFFNESS),
])
def test_the_schema_holds_the_stated_limits(field, limit):
    """Beyond the limits.py bounds a problem file is refused (exit 2), at them accepted."""
    base = yaml.safe_load(PROBLEMS[-1].read_text(encoding="utf-8"))
    section, block, name = field.split(".")
    for value, ok in ((limit.lower, True), (limit.upper, True), (0.5 * limit.lower, False), (2.0 * limit.upper, False)):
        data = copy.deepcopy(base)
        data[section][block][name] = value
        if ok:
            assert getattr(getattr(parse_problem(data, "test").loads, block), name) == value
        else:
            with pytest.raises(UserError, match=name):
                parse_problem(data, "test")


@pytest.mark.slow
def test_the_stiffest_string_answers_in_bounded_time(ye2023):
    """STRING_STIFFNESS's upper limit: the judge switches to Radau (issue 16: 1e9 N/mm ran
    past 10 minutes); here at 90 nodes the stage answers or fails with one line."""
    m = load_model(ye2023).with_(k=limits.STRING_STIFFNESS.upper)
    try:
        r = solve_loads(ye2023, CircleRoller(design_of(ye2023)), m, nodes=NODES)
        assert np.isfinite(r.summary()["tension_peak_N"])
    except SolveFailed as exc:
        assert "\n" not in str(exc)
