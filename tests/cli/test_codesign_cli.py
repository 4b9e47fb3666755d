"""`optdesign codesign` and run-all's codesign step (issue 13, item 5): bad
input, the folder rules of the ownership table, and which upstream results
the step reuses. The co-design itself is stubbed here (a real run takes
minutes: tests/cli/test_codesign_end_to_end.py, slow)."""

import json
from types import SimpleNamespace

import pytest
import yaml

import optdesign.pipeline as pipeline
import optdesign.report.stages as report_stages
from optdesign.cli import main
from optdesign.errors import SolveFailed
from optdesign.model import Design
from optdesign.output import check_target
from optdesign.pipeline import KEEPS, MARKERS, UNITS, WRITES, owns, results_folder, runall
from optdesign.pipeline.runall import run_problem, steps_named
from tests.conftest import TABLE2

FILES = ("codesign.json", "profile.csv", "profile.dxf", "profile.svg", "sequential/profile.csv", "codesign.pdf")


def problem_file(folder, **sections):
    f = folder / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2, **sections}))
    return f


def fake_write(out, result):
    for name in FILES:
        out.path(name).parent.mkdir(parents=True, exist_ok=True)
        out.path(name).write_text(f"{name}\n")
    return f"p codesign: stubbed -> {out.target}"


@pytest.fixture
def stubbed(monkeypatch):
    """The stage and its writer stubbed; the calls the stage got."""
    calls = []
    monkeypatch.setattr(pipeline, "codesign", lambda problem, **kw: calls.append(kw) or "result")
    monkeypatch.setattr(report_stages, "write_codesign_result", fake_write)
    return calls


@pytest.mark.parametrize("samples", ["5", "99", "100001", "1000000"])  # 1000000: 35 CPU-minutes (issue 27 item 13)
def test_samples_beyond_the_limit_is_exit_2_in_one_line_before_any_work(tmp_path, capsys, stubbed, samples):
    f = problem_file(tmp_path)
    assert main(["codesign", str(f), "--samples", samples, "--results", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("optdesign: error: --samples: must be between 100 and 100000,") and \
        len(err.strip().splitlines()) == 1, err
    assert stubbed == [] and not (tmp_path / "r").exists()


def test_a_bad_problem_file_is_exit_2_naming_it(tmp_path, capsys, stubbed):
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2, "robust": {"nodes": 15}}))
    assert main(["codesign", str(f), "--results", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert str(f) in err and "robust.nodes" in err and len(err.strip().splitlines()) == 1, err
    assert stubbed == []


def test_codesign_writes_its_default_folder_and_reruns_into_it(tmp_path, capsys, stubbed):
    f = problem_file(tmp_path)
    args = ["codesign", str(f), "--samples", "300", "--results", str(tmp_path / "r")]
    assert main(args) == 0
    assert main(args) == 0, capsys.readouterr().err
    out = tmp_path / "r" / "p" / "codesign"
    assert capsys.readouterr().out.splitlines() == [f"p codesign: stubbed -> {out}"] * 2
    assert sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file()) == sorted(FILES)
    assert stubbed == [{"samples": 300}, {"samples": 300}]


def test_codesign_refuses_a_folder_that_is_not_optdesigns(tmp_path, capsys, stubbed):
    f = problem_file(tmp_path)
    notes = tmp_path / "notes"
    notes.mkdir()
    (notes / "mine.txt").write_text("keep me")
    assert main(["codesign", str(f), "-o", str(notes)]) == 2
    assert stubbed == [] and (notes / "mine.txt").read_text() == "keep me"
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_a_failed_codesign_is_exit_3_with_failure_json(tmp_path, capsys, monkeypatch):
    def fail(problem, **kw):
        raise SolveFailed("p: the cam transcription did not converge (IPOPT Maximum_Iterations_Exceeded)")

    monkeypatch.setattr(pipeline, "codesign", fail)
    f = problem_file(tmp_path)
    out = tmp_path / "out"
    assert main(["codesign", str(f), "-o", str(out)]) == 3
    err = capsys.readouterr().err
    assert f"(details: {out / 'failure.json'})" in err and len(err.strip().splitlines()) == 1, err
    rec = json.loads((out / "failure.json").read_text())
    assert rec["success"] is False and rec["stage"] == "codesign" and "transcription" in rec["message"]


def test_the_table_has_a_codesign_row_and_its_folder_is_a_unit():
    assert WRITES["codesign"].folder == "codesign"
    assert "codesign" in UNITS and "codesign*" not in UNITS  # exactly codesign/, not every name starting so
    assert {"codesign.json", "codesign.pdf"} <= set(MARKERS)
    assert "codesign" in WRITES["run-all"].files


@pytest.mark.parametrize("command", ["optimize", "run-all"])
def test_optimize_and_run_all_keep_codesign_as_they_keep_cam_folders(tmp_path, command):
    target = tmp_path / "p"
    for rel in ("design.json", "codesign/codesign.json", "codesign/sequential/profile.csv", "cam-optimum/summary.json"):
        (target / rel).parent.mkdir(parents=True, exist_ok=True)
        (target / rel).write_text("old\n")
    check_target(target, owns(command), KEEPS[command], MARKERS)  # no UserError
    with results_folder(command, target) as out:
        out.write_json("design.json", {"new": True})
    assert (target / "codesign" / "codesign.json").read_text() == "old\n"
    assert (target / "codesign" / "sequential" / "profile.csv").read_text() == "old\n"


def test_run_all_without_the_codesign_step_keeps_the_old_codesign_folder(tmp_path):
    f = problem_file(tmp_path)
    target = tmp_path / "r" / "p" / "codesign"
    target.mkdir(parents=True)
    (target / "codesign.json").write_text("old\n")
    steps = [runall.Step("optimize", lambda run: run.out.write_json("design.json", {}) or "optimize",
                         WRITES["optimize"].files)]
    assert run_problem(f, tmp_path / "r", steps) == ["optimize"]
    assert (target / "codesign.json").read_text() == "old\n"


def test_codesign_is_run_alls_last_step_and_stages_choose_it():
    assert [s.name for s in runall.STEPS][-1] == "codesign"
    assert [s.name for s in steps_named("codesign,optimize")] == ["optimize", "codesign"]
    assert dict((s.name, s.writes) for s in runall.STEPS)["codesign"] == ("codesign",)


def fake_cam(design, L, profile):
    return SimpleNamespace(design=design, transcription=SimpleNamespace(L=L), solution=SimpleNamespace(profile=profile))


ROBUST = Design(r0=1.6, r1=1.2, r3=1.9, d=10.15, L=34.7)


def stub_run_all(monkeypatch, calls):
    """The search, the cam stage and the co-design under run-all's Study stubbed, recording what each got."""
    import importlib

    import optdesign.cam.run as cam_run
    import optdesign.design.optimize as design_optimize

    codesign_package = importlib.import_module("optdesign.codesign")  # od.codesign is the stage, not the package

    outcome = SimpleNamespace(result=SimpleNamespace(success=True), problem=None,
                              robust=SimpleNamespace(search=SimpleNamespace(success=True,
                                                                            point=SimpleNamespace(design=ROBUST))))
    monkeypatch.setattr(design_optimize, "optimize", lambda problem, result=None: calls.append("optimize") or outcome)
    monkeypatch.setattr(report_stages, "write_optimize", lambda out, o, figures: out.write_json("design.json", {}) or "opt")
    cams = {ROBUST: fake_cam(ROBUST, 34.9, "robust profile"), Design(**TABLE2): fake_cam(Design(**TABLE2), 34.8,
                                                                                        "article profile")}
    monkeypatch.setattr(cam_run, "cam_spec", lambda problem, design, *a: design)
    monkeypatch.setattr(cam_run, "transcribe", lambda problem, design, spec, tol=None: calls.append(("cam", design))
                        or cams[design])
    monkeypatch.setattr(cam_run, "with_march", lambda problem, t: t)
    monkeypatch.setattr(report_stages, "write_cam_result", lambda out, r: out.write_json("summary.json", {}) or "cam")

    def codesign(problem, cam, samples=None, article=True):
        calls.append(("codesign", cam("robust"), cam("baseline")))
        return "result"

    monkeypatch.setattr(codesign_package, "codesign", codesign)
    monkeypatch.setattr(report_stages, "write_codesign_result", fake_write)


def test_run_all_stages_optimize_codesign_runs_those_two_from_the_robust_design(tmp_path, capsys, monkeypatch):
    calls = []
    stub_run_all(monkeypatch, calls)
    folder = tmp_path / "problems"
    folder.mkdir()
    problem_file(folder)
    assert main(["run-all", str(folder), "--results", str(tmp_path / "r"), "--stages", "optimize,codesign"]) == 0
    assert capsys.readouterr().out.splitlines() == ["opt", f"p codesign: stubbed -> {tmp_path / 'r' / 'p' / 'codesign'}"]
    # one search; the cams of the robust design and of the baseline, made once each (by the co-design's asking)
    assert calls == ["optimize", ("cam", ROBUST), ("cam", Design(**TABLE2)),
                     ("codesign", (ROBUST.with_(L=34.9), "robust profile"),
                      (Design(**TABLE2).with_(L=34.8), "article profile"))]
    assert (tmp_path / "r" / "p" / "codesign" / "codesign.json").is_file()


def test_run_all_codesign_takes_the_cams_the_cam_step_made(tmp_path, monkeypatch):
    """Nothing is made twice: the robust design's cam is the sequential
    route, the baseline's cam the article's (each with its best string length)."""
    calls = []
    stub_run_all(monkeypatch, calls)
    f = problem_file(tmp_path, cam={"designs": ["robust", "baseline"]})
    run_problem(f, tmp_path / "r", steps_named("optimize,cam,codesign"))
    assert calls == ["optimize", ("cam", ROBUST), ("cam", Design(**TABLE2)),
                     ("codesign", (ROBUST.with_(L=34.9), "robust profile"),
                      (Design(**TABLE2).with_(L=34.8), "article profile"))]
