"""A hostile pass over issue 23's surfaces (the plate wing, operating points,
the loaded stroke) and the Python API on them. Each test failed before its fix."""

import pytest

import optdesign as od
from optdesign.errors import SolveFailed, UserError
from optdesign.loads.run import loads as loads_stage
from optdesign.loads.run import make_roller
from optdesign.problem import design_of, load_problem, parse_problem

from ..conftest import PROBLEMS


@pytest.fixture(scope="module")
def flight():
    return load_problem(PROBLEMS / "ye2023-flight.yaml")


# --- the plate wing has stated limits -------------------------------------------------------

@pytest.mark.parametrize("field, value, message", [
    ("mass_mg", 1e300, "wing.mass_mg: Input should be less than or equal to 100000"),  # was exit 0, stroke 0.0 deg
    ("mass_mg", 1e-300, "wing.mass_mg: Input should be greater than or equal to 0.01"),  # was a Radau traceback
    ("chord", 1e300, "wing.chord: Input should be less than or equal to 1000"),
    ("drag_coefficient", 1e300, "wing.drag_coefficient: Input should be less than or equal to 10"),
])
def test_the_plate_wing_beyond_its_stated_limits_is_one_line(flight, field, value, message):
    from optdesign.problem.pitch import as_read

    data = as_read(flight).model_dump(by_alias=True)
    data["wing"][field] = value
    with pytest.raises(UserError, match=message):
        parse_problem(data, "f.yaml")


# --- the Python API: a Problem that skipped validation --------------------------------------

def test_a_problem_made_by_model_copy_is_validated_by_the_api(flight):
    # pydantic's model_copy(update=...) skips every validator
    bad = flight.model_copy(update={"wing": flight.wing.model_copy(update={"mass_mg": 1e-300})})
    with pytest.raises(UserError, match=r"ye2023-flight \(Python API\): wing\.mass_mg: .* 0\.01"):
        od.Study(bad)
    with pytest.raises(UserError, match=r"wing\.mass_mg"):
        od.loads(bad)
    zero = flight.model_copy(update={"stroke": flight.stroke.model_copy(update={"harmonics": 0})})
    with pytest.raises(UserError, match=r"stroke\.harmonics"):
        od.optimize(zero)


# --- the judge's integration: scipy's own errors are a solver failure (exit 3) ----------------

def test_a_judge_whose_step_meets_a_non_finite_jacobian_is_a_solve_failure(flight):
    # below the schema (the stage called directly): a wing of 1e-300 mg; Radau's LU raised ValueError
    bad = flight.model_copy(update={"wing": flight.wing.model_copy(update={"mass_mg": 1e-300})})
    with pytest.raises(SolveFailed):
        loads_stage(bad, make_roller(design_of(bad), "circle"))


# --- the yield page of a line whose diameter error dominates (issue 24's string.tolerance) -----

def test_a_yield_whose_most_influential_error_is_the_lines_writes_its_pages(tmp_path, capsys):
    from optdesign.cli import main

    from ..conftest import problem_file

    small = {f"tolerances.{n}": 0.001 for n in ("r0", "r1", "r3", "d", "L")}
    f = problem_file(tmp_path, **small, **{"string.diameter": 0.2, "string.tolerance": 0.05})
    assert main(["yield", str(f), "--design", "baseline", "--samples", "1000", "-o", str(tmp_path / "o")]) == 0
    out = capsys.readouterr().out
    assert "most influential: string" in out, out  # the scatter page plotted PARAMS.index('string'): a traceback
    assert (tmp_path / "o" / "yield.pdf").stat().st_size > 0


@pytest.mark.parametrize("sweep, message", [
    ([], r"number of sweep frequencies: must be between 2 and 1000, got 0"),  # returned [] before
    (5, r"sweep: a list of frequencies \[Hz\], got 5"),  # a TypeError before
    ("10", r"sweep: a list of frequencies"),
])
def test_the_apis_loads_sweep_is_checked_as_the_options_count_is(flight, sweep, message):
    with pytest.raises(UserError, match=message):
        od.loads(flight, sweep=sweep)


@pytest.mark.parametrize("changes, message", [
    ({"loads": {"wing_load": {"model": "plate"}}}, r"^f\.yaml: wing\.mass_mg and wing\.chord: a plate wing load "),
    ({"wing": {"mass_mg": 200.0}, "loads": {"points": [{"frequency_hz": 10, "wing": "plate"}]}},
     r"^f\.yaml: wing\.chord: a plate wing load \(loads\.wing_load\.model or a point's wing: plate\)"),
])
def test_a_plate_wing_without_its_mass_or_chord_names_the_missing_field_first(changes, message):
    from ..conftest import TABLE2

    # was '<top level>: Value error, loads: a plate wing load needs wing.mass_mg and wing.chord'
    with pytest.raises(UserError, match=message):
        parse_problem({"name": "t", "design": dict(TABLE2), **changes}, "f.yaml")


def test_the_apis_revalidation_reads_the_problem_as_its_file_does(tmp_path):
    # bounds the file leaves out are no rule on its baseline: a full dump made them explicit
    # ("design.r0: baseline 6 lies outside bounds.r0 [0.5, 5]" for a file that simulate runs)
    from ..conftest import minimal_file

    f = minimal_file(tmp_path, "name: big\ndesign: {r0: 6.0, r1: 4.5, r3: 1.9, d: 30, L: 80}\n")
    assert od.simulate(load_problem(f)).stroke_left > 0


def test_one_operating_point_says_where_its_loaded_stroke_lies_not_a_band_of_0_deg(flight, monkeypatch):
    # a point at k = 0.1 N/mm: 'a band narrower than 0 deg (stroke.tolerance_deg below 0) is not held there'
    import optdesign.design.search as search

    monkeypatch.setattr(search, "judged_points", lambda p, d: ({"name": "10 Hz, k 0.1 N/mm", "stroke": 25.632},))
    spread, note = search.holdable_band(flight, design_of(flight))
    assert note == "; at the kinematic optimum the loaded stroke is 25.632 deg at 10 Hz, k 0.1 N/mm", note
    monkeypatch.setattr(search, "judged_points", lambda p, d: ({"name": "a", "stroke": 163.898},
                                                               {"name": "b", "stroke": 164.523}))
    spread, note = search.holdable_band(flight, design_of(flight))
    assert spread == pytest.approx(0.625) and "a band narrower than 0.625 deg" in note, note


def test_failure_and_result_lines_read_as_english_for_one_point_and_a_unitless_rule():
    from optdesign.design.search import violation_text
    from optdesign.report.stages import loaded_note

    row = {"name": "mode_separation", "equation": "new", "text": "|n f / f_mode - 1| >= 0.99", "margin": -0.9828,
           "unit": "-", "point": "10 Hz, 0.8 k"}
    assert violation_text(row) == "mode_separation (new: |n f / f_mode - 1| >= 0.99) violated by 0.9828 at 10 Hz, 0.8 k"
    assert violation_text({**row, "unit": "deg"}).endswith("violated by 0.9828 deg at 10 Hz, 0.8 k")
    # ye2023-flight-like file with no loads section: '(loaded 159.245-159.245 deg at 1 points, solve_ivp)'
    assert loaded_note([{"point": "10 Hz", "stroke_loaded_deg": 159.245}]) == " (loaded 159.245 deg at 10 Hz, solve_ivp)"
    assert loaded_note([{"point": "a", "stroke_loaded_deg": 159.2}, {"point": "b", "stroke_loaded_deg": 160.8}]) == \
        " (loaded 159.200-160.800 deg at 2 points, solve_ivp)"
    assert loaded_note([]) == ""
