"""The pipeline in the library: stages, run-all's steps, the objectives table."""

import json

import pytest

from optdesign import pipeline
from optdesign.cli import main
from optdesign.design import objectives
from optdesign.design.optimize import design_search
from optdesign.problem import load_problem
from optdesign.problem.schema import Problem
from tests.cli.test_optimize_cli import problem_file

FAST_CAM = {"cam.nodes": 72, "cam.harmonics": 3, "cam.march_steps": 90}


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


def test_cam_on_the_optimum_of_a_max_tolerance_problem(tmp_path, capsys):
    """Was a traceback: the cam stage searched max_tolerance as an NLP objective."""
    f = problem_file(tmp_path, objective="max_tolerance", **FAST_CAM)
    out = tmp_path / "cam"
    assert main(["cam", str(f), "--design", "optimum", "-o", str(out)]) == 0
    rec = json.loads((out / "summary.json").read_text())
    # The cam is made for the Chebyshev centre that optimize reports.
    assert rec["design"] == design_search(load_problem(f)).design.as_dict()


def test_run_all_searches_each_problem_once_and_the_cam_takes_that_optimum(tmp_path, monkeypatch):
    import optdesign.design.optimize as opt

    calls = []
    real = opt.search
    monkeypatch.setattr(opt, "search", lambda *a, **k: calls.append(a[0].name) or real(*a, **k))
    folder = tmp_path / "problems"
    folder.mkdir()
    problem_file(folder, **FAST_CAM)
    outcomes = pipeline.run_all(folder, tmp_path / "results", echo=lambda line: None,
                                stages="optimize,cam,loads")  # codesign: tests/cli/test_codesign_cli.py
    assert [exc for _, exc in outcomes] == [None]
    assert calls == ["ye-fast"]
    root = tmp_path / "results" / "ye-fast"
    design = json.loads((root / "design.json").read_text())["design"]
    assert json.loads((root / "cam-optimum" / "summary.json").read_text())["design"] == design


def test_run_all_steps_are_a_list_of_named_stages():
    assert [s.name for s in pipeline.RUN_ALL] == ["optimize", "cam", "loads", "codesign"]
