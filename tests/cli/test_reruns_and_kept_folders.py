"""A results folder is replaceable by the command that made it, and no command
deletes what another one wrote (issue 16, defects 1-3). The rules come from
one table, optdesign/pipeline/outputs.py."""

import json

import pytest
import yaml

from optdesign.cli import main
from optdesign.output import check_target
from optdesign.pipeline import KEEPS, MARKERS, UNITS, WRITES, owns, results_folder
from optdesign.pipeline.runall import Step, run_problem
from tests.conftest import TABLE2


def fill(folder, names):
    for rel in names:
        (folder / rel).parent.mkdir(parents=True, exist_ok=True)
        (folder / rel).write_text(f"{rel}\n")


def literal_files(command):
    return [n for n in owns(command) if "." in n and "*" not in n]


@pytest.mark.parametrize("command", sorted(WRITES))
def test_each_command_may_replace_the_folder_it_made(tmp_path, command):
    """Defect 1: yield.json, mechanism.gif, ... each mark a folder as optdesign's."""
    target = tmp_path / "t"
    fill(target, literal_files(command))
    with results_folder(command, target) as out:
        for name in literal_files(command):
            out.path(name).write_text("new\n")
    assert sorted(p.name for p in target.iterdir()) == sorted(literal_files(command))
    assert all((target / n).read_text() == "new\n" for n in literal_files(command))


def test_the_markers_are_every_file_name_of_the_table():
    for name in ("yield.json", "mechanism.gif", "samples.csv", "summary.json", "design.json", "failure.json"):
        assert name in MARKERS


def test_yield_reruns_into_its_own_folder(tmp_path, capsys, monkeypatch):
    """Defect 1 through the command line (the study itself stubbed: the rule is the folder's)."""
    import optdesign.pipeline as pipeline
    import optdesign.report.stages as stages

    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2}))
    monkeypatch.setattr(pipeline, "yield_of", lambda problem, which, samples: None)

    def write(out, problem, study, keep=None):
        for name in ("yield.json", "samples.csv", "yield.pdf"):
            out.path(name).write_text("x\n")
        return "written"

    monkeypatch.setattr(stages, "write_yield_result", write)
    args = ["yield", str(f), "--design", "baseline", "--samples", "200", "--results", str(tmp_path / "r")]
    assert main(args) == 0
    assert main(args) == 0, capsys.readouterr().err
    assert sorted(p.name for p in (tmp_path / "r" / "p" / "yield-baseline").iterdir()) == \
        ["samples.csv", "yield.json", "yield.pdf"]


@pytest.mark.parametrize("command", ["optimize", "run-all"])
def test_yield_and_animation_folders_do_not_block_the_shared_folder(tmp_path, command):
    """Defect 2: yield-*/ and animation-*/ are kept like cam-*/ and sweep-*/."""
    target = tmp_path / "p"
    fill(target, ["design.json", "yield-baseline/yield.json", "animation-baseline-circle/mechanism.gif",
                  "cam-optimum/summary.json", "sweep-d/sweep.csv"])
    check_target(target, owns(command), KEEPS[command], MARKERS)  # no UserError
    with results_folder(command, target) as out:
        out.write_json("design.json", {"new": True})
    for kept in ("yield-baseline", "animation-baseline-circle", "cam-optimum", "sweep-d"):
        assert (target / kept).is_dir(), kept
    assert set(UNITS) >= {"yield-*", "animation-*", "cam-*", "loads-*", "sweep-*"}


def test_run_all_keeps_what_other_commands_wrote(tmp_path):
    """Defect 3: cam-baseline, cam-robust, loads sweeps stay when run-all writes cam-optimum only."""
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2}))
    target = tmp_path / "r" / "p"
    others = ["cam-baseline/summary.json", "cam-robust/summary.json", "loads-baseline-circle-sweep/sweep.csv",
              "loads-robust-circle/summary.json", "yield-optimum/yield.json"]
    fill(target, ["design.json", "cam-optimum/summary.json", *others])

    def optimize(run):
        run.out.write_json("design.json", {"new": True})
        return "optimize"

    def cam(run):
        run.out.sub("cam-optimum").write_json("summary.json", {"new": True})
        return "cam"

    steps = [Step("optimize", optimize, WRITES["optimize"].files), Step("cam", cam, ("cam-*",))]
    assert run_problem(f, tmp_path / "r", steps) == ["optimize", "cam"]
    for rel in others:
        assert (target / rel).read_text() == f"{rel}\n", rel
    assert json.loads((target / "cam-optimum" / "summary.json").read_text()) == {"new": True}


def test_run_all_stages_keep_the_files_of_the_stages_left_out(tmp_path):
    """--stages cam must not delete optimize's design.json and report."""
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2}))
    target = tmp_path / "r" / "p"
    fill(target, ["design.json", "report.pdf", "baseline/summary.json"])
    steps = [Step("cam", lambda run: run.out.sub("cam-optimum").write_json("summary.json", {}) or "cam",
                  ("cam-*",))]
    run_problem(f, tmp_path / "r", steps)
    assert sorted(p.name for p in target.iterdir()) == ["baseline", "cam-optimum", "design.json", "report.pdf"]
