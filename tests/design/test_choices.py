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
