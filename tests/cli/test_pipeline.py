"""The pipeline in the library: stages, run-all's steps, the objectives table."""

import json

import pytest

from optdesign import pipeline
from optdesign.design import objectives
from optdesign.problem.schema import Problem


def test_schema_and_readme_take_the_objectives_from_the_table():
    field = Problem.model_json_schema()["properties"]["objective"]
    assert tuple(field["enum"]) == objectives.NAMES
    for row in objectives.OBJECTIVES.values():
        assert f"{row.name}: {row.description} [{row.unit}]" in field["description"]


def test_every_objective_is_reached_by_the_optimize_stage_or_names_its_stage():
    for row in objectives.OBJECTIVES.values():
        assert row.term is not None or (row.searched_as in objectives.OBJECTIVES and row.refine)
        assert (row.term is not None) == ("search" in row.stages)
    with pytest.raises(Exception, match="max_tolerance: not supported by the search stage"):
        objectives.objective("max_tolerance", "search")


@pytest.mark.slow
def test_cam_on_the_optimum_of_a_max_tolerance_problem(max_tolerance_study):
    """Was a traceback: the cam stage searched max_tolerance as an NLP objective.
    (In the library: the CLI's cam command is this stage and its writer.)"""
    from optdesign.report.cam_report import exported_certificate, summary

    problem = max_tolerance_study.problem
    r = pipeline.synthesise_cam(problem, "optimum")  # a study of its own: the cam stage makes its search
    rec = summary(r.outcome, r.method, r.which, exported_certificate(r.outcome, r.method)[2])  # summary.json
    # The cam is made for the Chebyshev centre that optimize reports (the session's outcome,
    # which tests/design/test_max_tolerance.py checks).
    assert rec["design"] == max_tolerance_study.outcome.result.design.as_dict()


@pytest.mark.slow
def test_run_all_searches_each_problem_once_and_the_cam_takes_that_optimum(run_all_folder):
    _, root, calls = run_all_folder  # run-all with opt.search counted (tests/conftest.py)
    assert calls == ["ye-fast"]
    design = json.loads((root / "design.json").read_text())["design"]
    assert json.loads((root / "cam-optimum" / "summary.json").read_text())["design"] == design


def test_run_all_steps_are_a_list_of_named_stages():
    assert [s.name for s in pipeline.STEPS] == ["optimize", "cam", "loads", "codesign"]
