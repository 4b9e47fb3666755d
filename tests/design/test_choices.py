"""Fixed and discrete design variables (issue 24): bounds.r3 as {fixed: v}, a
list, or {catalogue: bearings}; each choice a continuous search, ranked."""

import pytest
import yaml

from optdesign.cli import main
from optdesign.design.choices import choice_records, choices_of, variant
from optdesign.design.optimize import choose, design_search
from optdesign.errors import UserError
from optdesign.problem import load_problem, parse_problem

from ..conftest import PROBLEMS, TABLE2, problem_file

T = 0.2  # a line of 0.2 mm: catalogue radii are part radii, the search runs at pitch
HEIGHT = 4.5  # envelope.height: a double layer of bearings 2.3 mm wide or more does not fit
CATALOGUE = yaml.safe_load((PROBLEMS / "catalogue" / "bearings.yaml").read_text())["entries"]


@pytest.fixture(scope="module")
def searched(tmp_path_factory):
    folder = tmp_path_factory.mktemp("choices")
    f = problem_file(folder, name="ye-catalogue", **{"bounds.r3": {"catalogue": "bearings"}, "string.diameter": T,
                                                      "envelope.height": HEIGHT, "solver.starts": 1, "solver.nodes": 30})
    problem = load_problem(f)
    return folder, problem, choose(problem)


def test_every_entry_is_listed_with_its_figure_or_what_rules_it_out(searched):
    _, _, table = searched
    recs = choice_records(table)
    assert sorted(r["choice"] for r in recs) == sorted(str(e["name"]) for e in CATALOGUE)
    for rec in recs:
        entry = next(e for e in CATALOGUE if str(e["name"]) == rec["choice"])
        assert rec["r3_mm"] == entry["outer_diameter"] / 2 and rec["bore_radius_mm"] == entry["bore"] / 2
        if rec["status"] == "optimum":
            assert rec["objective"] > 0 and rec["constraint"] == ""
        else:
            assert rec["objective"] is None and rec["constraint"] and rec["amount"] > 0
        if 2 * entry["width"] > HEIGHT:  # the double layer does not fit: ruled out by its excess
            assert rec["status"] == "ruled out" and rec["amount"] == pytest.approx(2 * entry["width"] - HEIGHT)
    feasible = [r["objective"] for r in recs if r["status"] == "optimum"]
    assert len(feasible) >= 2 and feasible == sorted(feasible) and recs[0]["status"] == "optimum"


def test_the_chosen_entry_is_the_search_with_r3_fixed_there(searched):
    folder, _, table = searched
    best = table.best
    entry = next(e for e in CATALOGUE if str(e["name"]) == best.choice.label)
    f = problem_file(folder, name="ye-fixed", **{"bounds.r3": {"fixed": entry["outer_diameter"] / 2},
                                                 "string.diameter": T, "solver.starts": 1, "solver.nodes": 30,
                                                 "loads.losses.bearing_bore_radius": entry["bore"] / 2})
    fixed = load_problem(f)
    alone = design_search(fixed)
    assert alone.success and best.result.success
    assert alone.design.r3 == pytest.approx(entry["outer_diameter"] / 2 + T / 2, abs=1e-12)  # pitch, held exactly
    assert best.result.design.as_vector() == pytest.approx(alone.design.as_vector(), abs=1e-9)
    assert best.result.objective["value"] == pytest.approx(alone.objective["value"], rel=1e-9)
    assert best.problem.loads.losses.bearing_bore_radius == entry["bore"] / 2


def test_a_list_of_values_is_a_choice_each():
    p = parse_problem({"name": "t", "design": dict(TABLE2), "bounds": {"r3": [1.5, 2.0], "r0": [1.2, 1.3]}})
    labels = [c.label for c in choices_of(p)]
    assert labels == ["r0=1.2 r3=1.5", "r0=1.2 r3=2", "r0=1.3 r3=1.5", "r0=1.3 r3=2"]
    v = variant(p, choices_of(p)[1])
    assert (v.bounds.r0.lower, v.bounds.r0.upper, v.bounds.r3.lower, v.bounds.r3.upper) == (1.2, 1.2, 2.0, 2.0)


@pytest.mark.parametrize("bounds, message", [
    ({"r3": {"fixed": 4.5}}, "bounds.r3: Value error, fixed 4.5 lies outside the bounds [0, 4]"),
    ({"r3": {"lower": 1, "upper": 2, "fixed": 2.5}}, "fixed 2.5 lies outside the bounds [1, 2]"),
    ({"r3": {"catalogue": "bearing"}}, "unknown catalogue 'bearing' (known: bearings)"),
    ({"r3": []}, "bounds.r3.values: List should have at least 1 item"),
    ({"r1": {"catalogue": "bearings"}}, "r1: a catalogue gives bearings, so r3"),
    ({"r3": {"fixed": 1.5, "values": [1.5]}}, "give one of fixed, values, catalogue"),
])
def test_bad_choices_are_one_line(bounds, message):
    with pytest.raises(UserError) as err:
        parse_problem({"name": "t", "design": dict(TABLE2), "bounds": bounds}, "f.yaml")
    assert message in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize("bound, message", [
    ({"fixed": 9.0}, "bounds.r3: Value error, fixed 9 lies outside the bounds [0, 4]"),
    ({"catalogue": "pulleys"}, "bounds.r3.catalogue: Value error, unknown catalogue 'pulleys'"),
    ([], "bounds.r3.values: List should have at least 1 item"),
])
def test_bad_choices_exit_2_with_one_line(tmp_path, capsys, bound, message):
    f = problem_file(tmp_path, **{"bounds.r3": bound})
    assert main(["optimize", str(f), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err, err
    assert not (tmp_path / "o").exists()


def test_every_stage_of_the_optimum_runs_on_the_chosen_entry(searched):
    from optdesign.pipeline import Study

    _, problem, table = searched
    study = Study(problem)
    assert study.chosen("baseline") is problem  # the baseline keeps the file's bearing
    mine = study.chosen("optimum")  # no outcome yet: the study enumerates the choices itself
    best = next(e for e in CATALOGUE if str(e["name"]) == table.best.choice.label)
    assert mine.bounds.r3.lower == mine.bounds.r3.upper == pytest.approx(best["outer_diameter"] / 2 + T / 2)
    assert mine.loads.losses.bearing_bore_radius == best["bore"] / 2


def _row(name, value=None, amount=None):
    """A searched catalogue choice with an optimum of ``value``, or broken by ``amount`` mm (nan: no optimum)."""
    from types import SimpleNamespace

    from optdesign.design.choices import Choice, ChoiceRow
    from optdesign.problem.catalogue import bearings

    b = next(e for e in bearings() if e.name == name)
    if value is not None:
        result = SimpleNamespace(success=True, objective={"value": value, "unit": "um"})
    else:
        broken = [] if amount != amount else [{"name": "c", "equation": "e", "margin": -amount, "unit": "mm", "bound": 1}]
        result = SimpleNamespace(success=False, message="m", violated=lambda: broken)
    return ChoiceRow(Choice(name, {"r3": b.r3}, b), None, result)


def test_ties_within_the_stated_tolerance_go_to_the_smaller_bearing_then_the_name():
    from optdesign.design.choices import ranked

    v = 150.0
    rows = [_row("681", v * (1 + 3e-9)),  # smallest, but worse by 3e-9 of it: beyond precision.TIE, no tie
            _row("MR52", v), _row("691X", v * (1 - 1e-12)), _row("682", v), _row("681X", v * (1 + 5e-10)),
            _row("MR63", v * (1 - 1e-6))]  # better by 1e-6: first, though larger
    # the tie (within 1e-9 of 691X's): 681X (4 mm), then 682 and MR52 (5 x 1.5, bore 2: by name), then 691X (5 x 2)
    assert [r.choice.label for r in ranked("min_mismatch", rows).rows] == ["MR63", "681X", "682", "MR52", "691X", "681"]
    assert [r.choice.label for r in ranked("min_mismatch", rows[::-1]).rows] == \
        ["MR63", "681X", "682", "MR52", "691X", "681"]  # not the file's order
    maxed = [_row("691X", 2.0), _row("682", 2.0 * (1 - 1e-10)), _row("683", 2.0 * (1 + 1e-6))]
    assert [r.choice.label for r in ranked("max_margin", maxed).rows] == ["683", "682", "691X"]


def test_infeasible_ties_go_to_the_smaller_bearing_and_no_optimum_comes_last():
    from optdesign.design.choices import ranked

    rows = [_row("683", amount=float("nan")), _row("MR52", amount=0.25), _row("682", amount=0.25),
            _row("691X", amount=0.25 * (1 - 1e-12)), _row("681", amount=0.5), _row("681X", amount=float("nan"))]
    assert [r.choice.label for r in ranked("min_mismatch", rows).rows] == ["682", "MR52", "691X", "681", "681X", "683"]


# --- the shipped prototype: ye2023-flight buys its bearing and a 0.2 mm line -------------

FLIGHT = PROBLEMS / "ye2023-flight.yaml"


def test_the_shipped_prototype_states_its_line_and_keeps_table_2s_pitch_radii():
    from optdesign.problem.pitch import as_read

    p = load_problem(FLIGHT)
    read = as_read(p)
    assert read.string.diameter == 0.2 and read.bounds.r3.catalogue == "bearings"
    assert [c.label for c in choices_of(p)] == ["681", "691", "681X"]
    # the article's radii are pitch radii at t = 0: the parts are 0.1 mm smaller, the model's radii are Table 2's
    assert (p.design.r1, p.design.r3) == pytest.approx((1.2, 1.9), abs=1e-12)
    assert (p.manufacturing.r1_min, p.manufacturing.r3_min, p.bounds.r1.lower) == pytest.approx((0.8, 0.8, 0.9), abs=1e-12)
    assert "0.2 mm braided line" in FLIGHT.read_text() and "assumption" in FLIGHT.read_text()


@pytest.mark.slow
def test_the_shipped_catalogue_search_lists_each_entry_and_its_best_is_the_search_with_r3_fixed(tmp_path, flight_choices):
    problem, table = flight_choices  # choose(ye2023-flight), shared with tests/design/test_loaded_search.py
    recs = choice_records(table)
    assert sorted(r["choice"] for r in recs) == ["681", "681X", "691"]
    for rec in recs:  # each its figure, or its binding constraint and the amount
        assert (rec["status"] == "optimum" and rec["objective"] > 0) or (rec["constraint"] and rec["amount"] > 0), rec
    best = table.best
    assert best.feasible, best.result.message
    entry = next(e for e in CATALOGUE if str(e["name"]) == best.choice.label)
    fixed = load_problem(problem_file(tmp_path, name="flight-fixed", base="ye2023-flight.yaml", **{
        "bounds.r3": {"fixed": entry["outer_diameter"] / 2}, "solver.starts": problem.solver.starts,
        "loads.losses.bearing_bore_radius": entry["bore"] / 2}))
    alone = design_search(fixed)
    assert alone.success, alone.message
    assert alone.design.r3 == pytest.approx(entry["outer_diameter"] / 2 + 0.1, abs=1e-12)  # the pitch radius
    assert best.result.design.as_vector() == pytest.approx(alone.design.as_vector(), abs=1e-9)
    assert best.result.objective["value"] == pytest.approx(alone.objective["value"], rel=1e-9)
