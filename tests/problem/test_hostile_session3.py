"""What issue 27 still left after the last hostile pass: an axle wall the cam
has room for but whose stroke it cannot make; a loaded search with min_width
or max_tolerance; ... Each test failed before its fix."""

import numpy as np
import pytest

from optdesign.cam.run import cam_spec
from optdesign.design.boxed import box_edges, boxed
from optdesign.errors import UserError
from optdesign.model import JUDGE_POINTS, Design, simulate
from optdesign.model import Design as D
from optdesign.pipeline import with_settings
from optdesign.problem import load_problem

from ..conftest import PROBLEMS, problem_file
from .test_hostile_leftovers import _one_line


def _no_nlp(monkeypatch):
    import optdesign.cam.run as cam_run

    def refuse(*a, **k):
        raise AssertionError("the cam NLP ran")
    monkeypatch.setattr(cam_run, "synthesise", refuse)


# --- 1. cam.axle_wall inside the envelope but beyond the roller: the stroke is out of reach ---

TABLE2 = Design(1.7, 1.2, 1.9, 10.15, 34.7)


def test_a_circles_judged_stroke_times_its_radius_is_the_same_for_every_radius():
    # the claim check_axle_stroke stands on: the string paid out over a half-turn
    # does not depend on the roller's radius (to 1e-4), so stroke ~ 1/radius
    paid = [R * simulate(TABLE2.with_(r1=R), JUDGE_POINTS).stroke_left for R in (1.0, 1.2, 1.4, 1.6)]
    assert np.ptp(paid) < 1e-3 * np.mean(paid), paid


def test_an_axle_wall_beyond_the_roller_names_the_wall_and_the_degrees_short(ye2023):
    # baseline r1 = 1.2 mm, envelope 1.8 mm: the axle 0.5 + wall 0.9 = 1.4 mm fits the
    # envelope, but a circle of 1.4 mm turns 136.6 deg against the roller's 159.3 deg
    p = with_settings(ye2023, cam={"axle_wall": 0.9})
    with pytest.raises(UserError, match=r"^cam\.axle_wall: 0\.9 mm leaves the cam no room for its stroke: "
                                        r".* 1\.4 mm .* 136\.6 deg .* 159\.3 \+- 0\.5 deg .*: 22\.3 deg short$"):
        cam_spec(p, TABLE2)


def test_an_axle_wall_beyond_the_roller_is_one_line_exit_2_before_the_nlp(tmp_path, capsys, monkeypatch):
    _no_nlp(monkeypatch)
    f = problem_file(tmp_path, **{"cam.axle_wall": 0.9})
    err = _one_line(capsys, ["cam", str(f), "--design", "baseline", "-o", str(tmp_path / "o")], 2)
    assert "cam.axle_wall: 0.9 mm" in err and "22.3 deg short" in err, err
    assert not (tmp_path / "o").exists()


def test_an_axle_wall_a_little_beyond_the_roller_within_the_tolerance_is_no_error(ye2023):
    # 1.202 mm: the circle of 1.202 mm is 0.27 deg short of 159.3, inside +-0.5 deg
    p = with_settings(ye2023, cam={"axle_wall": 0.702})
    assert cam_spec(p, TABLE2).axle_min == pytest.approx(1.202)


# --- 2. a loaded search with min_width or max_tolerance ---------------------------------

def test_max_tolerance_under_a_loaded_stroke_is_one_line_exit_2_naming_the_objective(tmp_path, capsys):
    # its tolerance LP holds the sizing rules only: its centring left the loaded band, past 300 s
    f = problem_file(tmp_path, base="ye2023-flight.yaml", objective="max_tolerance")
    (tmp_path / "catalogue").symlink_to(PROBLEMS / "catalogue")
    err = _one_line(capsys, ["optimize", str(f), "-o", str(tmp_path / "o")], 2)
    assert "objective: max_tolerance is not supported under stroke.judged: loaded" in err, err
    assert not (tmp_path / "o").exists()


def test_a_box_cuts_each_range_round_its_start_and_names_the_sides_it_stops_at():
    p = load_problem(PROBLEMS / "ye2023.yaml")  # r0 [0.5, 3.75], d [3, 12.5]
    box = boxed(p, {"r0": 0.6, "r1": 1.2, "r3": 1.9, "d": 10.0}, 0.05)
    assert (box.bounds.r0.lower, box.bounds.r0.upper) == (0.5, pytest.approx(0.7625))  # never widened
    assert (box.bounds.d.lower, box.bounds.d.upper) == (pytest.approx(9.525), pytest.approx(10.475))
    assert box_edges(p, box, D(0.5, 1.2, 1.9, 10.475, 34.7)) == ["d"]  # r0 at the problem's own bound
    assert box_edges(p, box, D(0.7625, 1.2, 1.9, 10.0, 34.7)) == ["r0"]


@pytest.mark.slow  # about 60 CPU-s: the free loaded NLP fails (37 s), then four boxes
def test_a_loaded_min_width_search_finds_a_design_the_judge_keeps():
    from optdesign.design.search import search
    p = load_problem(PROBLEMS / "ye2023-flight.yaml")
    p = with_settings(p, objective="min_width", solver={"starts": 2},
                      bounds={"r3": {"lower": 0.0, "upper": 3.75}})
    r = search(p)
    assert r.success, r.message  # before the box: exit 3 "no feasible design" (loaded_stroke at 10.5 Hz)
    assert not any(row["violated"] for row in r.constraints)
    assert 2 * (r.design.r0 + r.design.r3) < 4.05  # the kinematic optimum's 4.10 mm, moved into the loaded band


# --- 3. every benchmark: --help is its docstring, a bad argument one line and exit 2 ------

BENCHMARKS = PROBLEMS.parent / "benchmarks"


def _bench_args():
    import sys
    sys.path.insert(0, str(BENCHMARKS))
    try:
        import _args
    finally:
        sys.path.remove(str(BENCHMARKS))
    return _args


def test_a_benchmarks_bad_name_is_one_line_exit_2_and_none_is_the_default(capsys):
    parse = _bench_args().parse
    assert parse("doc", [], names=["ye2023"], what="problem").problem == []
    with pytest.raises(SystemExit) as e:
        parse("doc", ["--help"], names=["ye2023"])
    assert e.value.code == 0 and "doc" in capsys.readouterr().out
    for bad in (["zz"], ["--bogus"]):
        with pytest.raises(SystemExit) as e:
            parse("doc", bad, names=["ye2023"])
        err = capsys.readouterr().err
        assert e.value.code == 2 and err.count("\n") == 1 and "error:" in err, err


@pytest.mark.slow  # a process per benchmark and argument: imports only, no benchmark runs
@pytest.mark.parametrize("script", sorted(p.name for p in BENCHMARKS.glob("*.py") if p.name != "_args.py"))
def test_every_benchmark_answers_help_and_refuses_a_bad_argument_before_any_work(script):
    import subprocess
    import sys
    run = lambda *a: subprocess.run([sys.executable, str(BENCHMARKS / script), *a], capture_output=True,  # noqa: E731
                                    text=True, timeout=60, cwd=PROBLEMS.parent,
                                    env={"PYTHONPATH": str(PROBLEMS.parent), "PATH": "/usr/bin:/bin"})
    h = run("--help")
    assert h.returncode == 0 and "usage:" in h.stdout and "Traceback" not in h.stderr, h.stderr
    b = run("--bogus")
    assert b.returncode == 2 and b.stderr.count("\n") == 1 and "Traceback" not in b.stderr, b.stderr


# --- 4. the Ctrl-C flake: run-all 0.05 s in, exit 130 with an empty stderr -----------------

def test_the_interrupt_line_goes_beneath_a_quiet_stderr_a_ctrl_c_left_behind(capsys):
    import sys

    from optdesign.cli import _interrupted
    from optdesign.solvers.ipopt import _QuietOnInterrupt
    real = sys.stderr
    sys.stderr = _QuietOnInterrupt(real, [2])  # a guard's quiet stream, interrupted, never put back
    try:
        assert _interrupted() == 130
    finally:
        sys.stderr = real
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "interrupted; nothing written" in err, err


def test_a_ctrl_c_the_restored_handler_raises_in_the_guards_exit_leaves_stderr_whole(monkeypatch):
    # the SIGINT lands during the solve's last C call and is handled just after the
    # guard puts back the previous handler: it raises there, in the guard's finally
    import signal as real_signal
    import sys
    import types

    import optdesign.solvers.ipopt as ipopt
    entered = []

    def fake_signal(sig, handler):
        old = real_signal.signal(sig, handler)
        if entered and handler is not ipopt_note[0] and callable(handler):
            handler(sig, None)  # the pending Ctrl-C, handled by the handler now in place
        return old
    ipopt_note = [None]
    shim = types.SimpleNamespace(**{n: getattr(real_signal, n) for n in ("SIGINT", "getsignal")}, signal=fake_signal)
    monkeypatch.setattr(ipopt, "signal", shim)
    monkeypatch.setattr(ipopt, "stop_if_interrupted", lambda: None)
    stderr = sys.stderr
    previous = real_signal.getsignal(real_signal.SIGINT)

    def raising(signum, frame):
        raise KeyboardInterrupt
    real_signal.signal(real_signal.SIGINT, raising)
    try:
        with pytest.raises(KeyboardInterrupt):
            with ipopt.interrupts_raised():
                ipopt_note[0] = real_signal.getsignal(real_signal.SIGINT)  # the guard's own handler
                entered.append(True)
        assert sys.stderr is stderr
    finally:
        real_signal.signal(real_signal.SIGINT, previous)
        sys.stderr = stderr


# --- 5. the newest surfaces: the keeper's hubs, operating points' names and twins ----------

def _refused(tmp_path, capsys, base, changes, text):
    f = problem_file(tmp_path, base=base, **changes)
    if not (tmp_path / "catalogue").exists():
        (tmp_path / "catalogue").symlink_to(PROBLEMS / "catalogue")
    err = _one_line(capsys, ["simulate", str(f), "-o", str(tmp_path / "o")], 2)
    assert text in err, err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize(("radius", "text"), [
    # before: exit 0 with a 20 mm hub on rollers 10.15 mm apart (RMS current 428 mA)
    (10.0, "loads.phase_keeper.radius: 10 mm: the two rollers' keeper hubs overlap at bounds.d.lower = 3 mm, "
           "where the search may put the rollers (2 r >= d), by 17 mm"),
    # before: exit 3 after 14 CPU-s, "the periodic loads NLP did not converge", naming nothing
    (0.001, "loads.phase_keeper.radius: 0.001 mm lies inside the roller's axle (loads.losses.axle_radius 0.5 mm), "
            "by 0.499 mm"),
])
def test_a_keeper_hub_inside_its_axle_or_over_the_other_rollers_is_one_line_exit_2(tmp_path, capsys, radius, text):
    _refused(tmp_path, capsys, "ye2023-flight.yaml", {"loads.phase_keeper.radius": radius}, text)


def test_a_keeper_hub_that_clears_the_closest_rollers_is_no_error():
    p = with_settings(load_problem(PROBLEMS / "ye2023-flight.yaml"), loads={"phase_keeper": {"stiffness": 120.0, "radius": 1.49}})
    assert p.loads.phase_keeper.radius == 1.49  # 2 r = 2.98 < bounds.d.lower 3


@pytest.mark.parametrize("name", ["", "  ", "a\nb", "tab\there"])
def test_a_points_name_that_would_break_a_one_line_message_is_refused(tmp_path, capsys, name):
    # before: accepted, and a failure naming the point printed more than one line
    _refused(tmp_path, capsys, "ye2023-flight.yaml", {"loads.points": [{"frequency_hz": 10.0, "name": name}]},
             "loads.points.0.name: Value error")


def test_the_same_unnamed_point_twice_is_refused_naming_both(tmp_path, capsys):
    # before: accepted; both judged, both named "10 Hz" in messages and records
    _refused(tmp_path, capsys, "ye2023-flight.yaml",
             {"loads.points": [{"frequency_hz": 10.0}, {"frequency_hz": 9.5}, {"frequency_hz": 10.0}]},
             "points.2: the same operating point as points.0")


def test_the_same_values_under_two_names_are_two_points():
    p = with_settings(load_problem(PROBLEMS / "ye2023-flight.yaml"),
                      loads={"points": [{"frequency_hz": 10.0, "name": "a"}, {"frequency_hz": 10.0, "name": "b"}]})
    assert [q.name for q in p.loads.points] == ["a", "b"]


def test_a_point_at_the_stated_100_hz_is_not_beyond_the_stated_band():
    # before: a set 100 Hz judged 100.00000000000001 Hz, and the loaded search of a
    # flight file with a 100 Hz point exited 3 "100 Hz, beyond the 0.5 to 100 Hz"
    from optdesign.design.candidates import baseline_design
    from optdesign.loads.params import load_model
    from optdesign.loads.rollers import CircleRoller
    from optdesign.loads.run import beyond_model, judged_frequency, solve_loads
    p = load_problem(PROBLEMS / "ye2023.yaml")
    r = solve_loads(p, CircleRoller(baseline_design(p)), load_model(p, "frequency", 100.0))
    assert judged_frequency(r.judged) == pytest.approx(100.0, rel=1e-12)
    assert beyond_model(r.judged) == ""


def test_a_listed_value_given_twice_is_refused_as_an_entry_given_twice_is(tmp_path, capsys):
    # before: accepted, the search ran r3 = 1.9 twice, two rows named r3=1.9 in choices.csv
    _refused(tmp_path, capsys, "ye2023.yaml", {"bounds.r3": {"values": [1.9, 1.5, 1.9]}},
             "bounds.r3: Value error, values: 1.9 given twice")


def test_a_race_friction_per_string_bearings_would_drop_is_refused(tmp_path, capsys):
    # before: exit 0 with the same figures as race_friction 0 (RMS current 376.7 mA both)
    _refused(tmp_path, capsys, "ye2023-flight.yaml", {"loads.losses.race_friction": 0.2},
             "losses.race_friction: 0.2 is unused under bearings: per_string")


def test_a_held_loaded_band_without_a_loaded_stroke_is_refused(tmp_path, capsys):
    # before: exit 0, the setting dropped unsaid (ye2023 judges its stroke kinematic)
    _refused(tmp_path, capsys, "ye2023.yaml", {"robust.loaded_band": "held"},
             "robust.loaded_band: held applies under stroke.judged: loaded only")
