"""A hostile pass over the parts as ordered (issue 24): a string thicker than
its roller wherever a radius is given, and fixed, listed and catalogue
bounds. Each case found a defect (a traceback, an exit 0 that should be 2);
each test failed before its fix."""

import pytest

from optdesign.cli import main
from optdesign.design.choices import choices_of, variant
from optdesign.design.optimize import design_search
from optdesign.errors import UserError
from optdesign.problem import load_problem, parse_problem
from optdesign.problem.schema import Problem

from ..conftest import TABLE2, problem_file


def _exit_2_one_line(capsys, argv, needle):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and needle in err, err


# --- a string thicker than its roller, given where a radius can be given ------------------

@pytest.mark.parametrize("values, needle", [
    ("0.3:1.2:4", "sweep r1 = 0.3 mm: a 0.9 mm line (string.diameter) is thicker than that roller"),
    ("0.45:1.2:4", "sweep r1 = 0.45 mm: a 0.9 mm line"),  # as thick as the roller: cannot wind either
])
def test_a_sweep_value_thinner_than_the_line_is_exit_2(tmp_path, capsys, values, needle):
    f = problem_file(tmp_path, **{"string.diameter": 0.9})
    _exit_2_one_line(capsys, ["sweep", str(f), "--param", "r1", "--values", values, "-o", str(tmp_path / "o")], needle)
    assert not (tmp_path / "o").exists()


def test_a_negative_part_radius_in_a_sweep_names_the_value_given(tmp_path, capsys):
    # at t = 0.9 a part of -0.05 mm would have run at pitch +0.4 mm
    f = problem_file(tmp_path, **{"string.diameter": 0.9})
    _exit_2_one_line(capsys, ["sweep", str(f), "--param", "r3", "--values=-0.05:1:4", "-o", str(tmp_path / "o")],
                     "sweep r3 = -0.05 mm: a part radius cannot be negative")


def test_a_fixed_roller_thinner_than_the_line_names_the_fixed_field():
    with pytest.raises(UserError, match=r"the roller of bounds\.r1\.fixed = 0\.4 mm"):
        parse_problem({"name": "t", "design": dict(TABLE2), "string": {"diameter": 0.9},
                       "bounds": {"r1": {"lower": 0.3, "upper": 2, "fixed": 0.4}}}, "f.yaml")


# --- bounds: lists, fixed values ----------------------------------------------------------

@pytest.mark.parametrize("r3, message", [
    (["1.5", 1.9], "bounds.r3.values: Value error, must be a number, not text"),
    ([True], "bounds.r3.values: Value error, booleans are not numbers"),
])
def test_listed_values_take_numbers_only(r3, message):
    with pytest.raises(UserError, match=message):
        parse_problem({"name": "t", "design": dict(TABLE2), "bounds": {"r3": r3}}, "f.yaml")


def test_more_choices_than_the_limit_are_exit_2_before_any_search(tmp_path, capsys):
    many = [round(1.0 + 0.01 * i, 3) for i in range(100)]
    f = problem_file(tmp_path, **{"bounds.r0": many, "bounds.r1": many, "bounds.r3": {"catalogue": "bearings"}})
    _exit_2_one_line(capsys, ["optimize", str(f), "-o", str(tmp_path / "o")],
                     "100 (r0) x 100 (r1) x 14 (r3) = 140000 choices, each a design search: at most 200")


def test_a_pin_fixed_at_zero_survives_its_round_trip():
    # r3 = 0 is a pin (the pitch radius t/2); a fixed 0 made upper = 0, which the schema refused on reload
    p = parse_problem({"name": "t", "design": dict(TABLE2), "bounds": {"r3": {"fixed": 0}}})
    assert Problem.model_validate_json(p.model_dump_json()).bounds.r3.upper == 0.0
    listed = parse_problem({"name": "t", "design": dict(TABLE2), "bounds": {"r3": [0.0, 1.9]}})
    assert variant(listed, choices_of(listed)[0]).bounds.r3.fixed == 0.0


def test_fixed_variables_whose_loop_cannot_close_are_no_optimum_not_a_traceback(tmp_path):
    # r0 + r3 + r1 >= 0.5 + 3.5 + 0.5 > 0.75 d = 4.5: no start closes, the starting guesses were NaN
    f = problem_file(tmp_path, **{"bounds.r3": {"fixed": 3.5}, "bounds.d": {"fixed": 6.0}, "solver.starts": 1})
    result = design_search(load_problem(f))
    assert not result.success and "no feasible design" in result.message


@pytest.mark.parametrize("values, message", [
    ([1.0] * 100_000, "number of values: must be between 2 and 1000, got 100000"),  # it ran 100,000 closures
    ([], "number of values: must be between 2 and 1000, got 0"),  # an empty sweep was returned, nothing said
    ([float("nan"), 1.0], "values: nan is not a finite number"),
    (["1.0", 1.2], "values: '1.0' is not a finite number"),  # a TypeError deep in the sweep
])
def test_the_api_sweep_checks_its_values_as_the_cli_does(values, message):
    import optdesign as od

    p = parse_problem({"name": "t", "design": dict(TABLE2)})
    with pytest.raises(UserError, match=message):
        od.sweep(p, "r1", values)


# --- the catalogue's entries filter, and issue 24's bad input, end to end ---------------

@pytest.mark.parametrize("changes, needle", [
    ({"bounds.r3": {"catalogue": "bearings", "entries": [681, "MR5"]}},
     "bounds.r3: Value error, entries: 'MR5' not in catalogue bearings (known: 681, 691,"),
    ({"bounds.r3": {"catalogue": "bearings", "entries": []}}, "bounds.r3.entries: List should have at least 1 item"),
    ({"bounds.r3": {"catalogue": "bearings", "entries": ["681", 681]}}, "bounds.r3: Value error, entries: 681 given twice"),
    ({"bounds.r3": {"entries": ["681"]}}, "entries: name entries of a catalogue (give catalogue: bearings beside)"),
    ({"bounds.r3": {"lower": 1.0, "upper": 3.0, "fixed": 3.5}}, "fixed 3.5 lies outside the bounds [1, 3]"),
    ({"bounds.r3": {"catalogue": "bearing"}}, "unknown catalogue 'bearing' (known: bearings)"),
    ({"bounds.r1": []}, "bounds.r1.values: List should have at least 1 item"),
    ({"string.diameter": 0.2, "bounds.r1": {"lower": 0.05, "upper": 3.0, "fixed": 0.09}},
     "string.diameter: a 0.2 mm line is thicker than the roller of bounds.r1.fixed = 0.09 mm"),
    ({"string.diameter": 0.3, "bounds.r1": {"lower": 0.1, "upper": 3.0}},
     "string.diameter: a 0.3 mm line is thicker than the roller of bounds.r1.lower = 0.1 mm"),
])
def test_bad_parts_are_one_line_and_exit_2_before_any_search(tmp_path, capsys, changes, needle):
    f = problem_file(tmp_path, **changes)
    _exit_2_one_line(capsys, ["optimize", str(f), "-o", str(tmp_path / "o")], needle)
    assert not (tmp_path / "o").exists()


def test_the_entries_filter_offers_those_entries_only_and_counts_them_against_the_limit():
    p = parse_problem({"name": "t", "design": dict(TABLE2),
                       "bounds": {"r3": {"catalogue": "bearings", "entries": ["MR52", 681, "681X"]}}})
    chosen = choices_of(p)
    assert [c.label for c in chosen] == ["681", "681X", "MR52"]  # the catalogue's order
    assert [(c.bearing.outer_diameter, c.bearing.bore) for c in chosen] == [(3.0, 1.0), (4.0, 1.5), (5.0, 2.0)]
    many = [round(1.0 + 0.01 * i, 3) for i in range(100)]
    with pytest.raises(UserError, match=r"100 \(r0\) x 3 \(r3\) = 300 choices"):
        parse_problem({"name": "t", "design": dict(TABLE2),
                       "bounds": {"r0": many, "r3": {"catalogue": "bearings", "entries": ["MR52", 681, "681X"]}}})
