"""Leftovers of the last hostile pass (issue 27 item 3): an axle wall the cam
has no room for, named constraints without a "relax with" hint, and a fixed
design that cannot close reported "by inf". Each test failed before its fix."""

import re

import pytest

from optdesign.cam.run import cam_spec
from optdesign.cam.transcription import _transcription
from optdesign.cli import main
from optdesign.design.constraints import RELAXED_BY, constraints_for
from optdesign.errors import UserError
from optdesign.model import Design
from optdesign.objectives_catalog import INFO
from optdesign.pipeline import with_settings
from optdesign.problem import load_problem
from optdesign.solvers.opti import Violation

from ..conftest import PROBLEMS, problem_file


def _one_line(capsys, argv, code):
    assert main(argv) == code
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


# --- 1. cam.axle_wall beyond the cam's room: exit 2 before any NLP -----------------------

def test_an_axle_wall_beyond_the_cams_room_names_the_wall_and_the_amount(ye2023):
    # r1 = 0.8 (ye2023's optimum): the envelope is 1.5 r1 = 1.2 mm; the axle 0.5 + wall 0.9 = 1.4 mm
    p = with_settings(ye2023, cam={"axle_wall": 0.9})
    with pytest.raises(UserError, match=r"^cam\.axle_wall: 0\.9 mm leaves the cam no room: .* 1\.4 mm .* "
                                        r"1\.2 mm: 0\.2 mm too much$"):
        cam_spec(p, Design(1.0, 0.8, 1.9, 10.15, 34.7))


def test_an_axle_wall_beyond_the_cams_room_is_one_line_exit_2_from_the_command(tmp_path, capsys):
    f = problem_file(tmp_path, **{"cam.axle_wall": 0.9})
    err = _one_line(capsys, ["cam", str(f), "--design", "baseline", "--set", "r1=0.8", "--set", "r0=1.0",
                             "-o", str(tmp_path / "o")], 2)
    assert "cam.axle_wall: 0.9 mm" in err and "0.2 mm too much" in err, err
    assert not (tmp_path / "o").exists()


def test_an_axle_wall_that_fits_is_no_error(ye2023):
    assert cam_spec(ye2023, Design(1.0, 0.8, 1.9, 10.15, 34.7)).axle_min == pytest.approx(0.8)  # r1_min wins


# --- 2. every named constraint has a "relax with" hint ----------------------------------

# The model's own equations and the objective's epigraphs: no problem-file setting relaxes them.
NOT_RULES = re.compile(r"closure|epigraph|turning_point|_gap|periodic|collocation")


def _named_rows():
    names = set()
    for base in ("ye2023.yaml", "ye2023-flight.yaml"):
        p = load_problem(PROBLEMS / base)
        for objective in INFO:
            for view in (None, "kinematic", "loaded"):
                names |= {c.name for c in constraints_for(p, objective, view)}
    for bottom in (4, None):  # the cam transcription, with a stroke window and with a waveform
        names |= {n.name for n in _transcription(16, 2, bottom).opti.named}
    return names


def test_every_named_constraint_has_a_relax_with_hint():
    rows = _named_rows()
    assert {"axle_clearance", "wrap", "loaded_stroke", "mode_separation", "collision"} <= rows
    missing = sorted(n for n in rows if not NOT_RULES.search(n) and not RELAXED_BY.get(n))
    assert not missing, missing
    assert "cam.axle_wall" in RELAXED_BY["axle_clearance"] and RELAXED_BY["wrap"] == ("cam.max_wrap_turns",)
    assert "tolerances.yield" in RELAXED_BY["collision_backed_off"]  # the co-design's backed-off rows


def test_a_cam_failure_naming_wrap_names_max_wrap_turns(tmp_path, capsys, monkeypatch):
    import optdesign.cam.run as cam_run
    from optdesign.errors import SolveFailed

    def fail(*a, **k):
        raise SolveFailed("cam: IPOPT did not converge; worst: wrap by 0.3 at 7, axle_clearance by 0.01 at 2")

    monkeypatch.setattr(cam_run, "transcribe", fail)
    f = problem_file(tmp_path)
    err = _one_line(capsys, ["cam", str(f), "--design", "baseline", "-o", str(tmp_path / "o")], 3)
    assert "wrap: cam.max_wrap_turns" in err and "axle_clearance: cam.axle_wall" in err, err


# --- 3. an unclosable fixed design: a finite amount, not "by inf" -----------------------

def test_fixed_variables_no_design_can_meet_name_the_rule_and_a_finite_amount(tmp_path, capsys):
    # r3 fixed 3.5: 2 (r0 + r3) >= 2 (0.5 + 3.5) = 8 > D_width 7.5 for every r0 in the bounds
    f = problem_file(tmp_path, **{"bounds.r3": {"fixed": 3.5}, "bounds.d": {"fixed": 6.0}, "solver.starts": 1})
    err = _one_line(capsys, ["optimize", str(f), "-o", str(tmp_path / "o")], 3)
    assert "inf" not in err.replace("infeasible", ""), err
    assert "bearing_width (Eq. 10: 2 (r0 + r3) <= D_width) by at least 0.5 mm" in err, err
    assert "envelope.D_width" in err, err


def test_a_violation_that_is_not_a_number_says_so_in_words():
    assert str(Violation("turning_point_max", float("inf"), 3)) == \
        "turning_point_max not finite at the last iterate (the model has no value there) at 3"
    assert str(Violation("closure", 0.0123)) == "closure by 0.0123"


def test_an_axle_that_alone_fills_the_cams_room_names_the_axle_radius(ye2023):
    p = with_settings(ye2023, loads={"losses": {"axle_radius": 5.0}})
    with pytest.raises(UserError, match=r"^loads\.losses\.axle_radius: 5 mm leaves the cam no room"):
        cam_spec(p, Design(1.7, 1.2, 1.9, 10.15, 34.7))


@pytest.mark.parametrize("text, hinted, not_hinted", [
    # the unreachable loaded band's line (ye2023-flight at stroke.tolerance_deg 0.01) hinted span from its prose
    ("c: no feasible design: loaded_stroke (Eq. 11, loaded (new): ...) violated by 2.283 deg at 9.5 Hz; at the "
     "kinematic optimum the loaded strokes span 163.898-164.523 deg", "loaded_stroke", "span:"),
    ("c: IPOPT found no optimum, and the least-violating design is not a mechanism: stroke 361 deg is a full "
     "turn or more: the string would wrap onto itself", None, "wrap:"),
    ("c: worst: wrap by 0.3 at 7", "wrap", None),
    ("c: worst: turning_point_max by 1, span not finite at the last iterate", "span", None),
    ("c: no design reaches yield 95 %: stroke_min limits it", "stroke_min", None),
])
def test_a_hint_follows_a_constraint_named_as_one_not_the_word_in_prose(text, hinted, not_hinted):
    from optdesign.cli import _relaxing

    out = _relaxing(text)
    if hinted:
        assert f"{hinted}: " in out.split("settings that relax it:", 1)[-1], out
    if not_hinted:
        assert not_hinted not in out.split(text, 1)[-1], out


def test_choices_that_the_bounds_rule_out_are_ranked_by_their_least_violation(tmp_path, capsys):
    # r1 listed 0.5 and 0.6, both below r1_min 0.8: the nearer one (0.2 mm short) is the one named
    f = problem_file(tmp_path, **{"bounds.r1": [0.5, 0.6], "solver.starts": 1})
    err = _one_line(capsys, ["optimize", str(f), "-o", str(tmp_path / "o")], 3)
    assert "roller_min (Eq. 12: r1 >= 0.8) by at least 0.2 mm (the least-violating choice, r1=0.6)" in err, err
