"""Exit 3 always leaves failure.json over the old set (issue 16, defect 10)."""

import json

import pytest
import yaml

import optdesign.pipeline as pipeline
from optdesign.cli import main
from optdesign.errors import SolveFailed
from tests.conftest import TABLE2


def unreachable(*args, **kwargs):
    raise SolveFailed("p: no robust design: no back-off reaches the target yield")


@pytest.mark.parametrize("args,stage,folder", [
    (["yield", "--design", "robust"], "yield_of", "yield-robust"),
    (["cam", "--design", "robust"], "synthesise_cam", "cam-robust"),
    (["loads", "--voltage", "0.05"], "loads", "loads-baseline-circle"),
    (["animate", "--design", "robust"], "animate", "animation-robust-circle"),
])
def test_a_failed_stage_writes_failure_json_and_exits_3(tmp_path, capsys, monkeypatch, args, stage, folder):
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2}))
    monkeypatch.setattr(pipeline, stage, unreachable)
    assert main([args[0], str(f), *args[1:], "--results", str(tmp_path / "r")]) == 3
    err = capsys.readouterr().err
    record = tmp_path / "r" / "p" / folder / "failure.json"
    assert len(err.strip().splitlines()) == 1 and str(record) in err, err
    rec = json.loads(record.read_text())
    assert rec["success"] is False and "no robust design" in rec["message"] and rec["stage"] == args[0]


def test_a_failure_keeps_the_old_set_beside_the_record(tmp_path, monkeypatch):
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2}))
    target = tmp_path / "y"
    target.mkdir()
    (target / "yield.json").write_text("old\n")
    monkeypatch.setattr(pipeline, "yield_of", unreachable)
    assert main(["yield", str(f), "-o", str(target)]) == 3
    assert (target / "yield.json").read_text() == "old\n" and (target / "failure.json").exists()


def test_a_missed_waveform_writes_the_cam_and_failure_json(tmp_path, capsys, monkeypatch):
    import optdesign.report.stages as stages

    class Outcome:
        def check_waveform(self, name):
            raise SolveFailed(f"{name}: the cam misses the prescribed waveform by 53.4 deg")

    class Result:
        outcome = Outcome()

    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2}))
    monkeypatch.setattr(pipeline, "synthesise_cam", lambda *a, **k: Result())
    monkeypatch.setattr(stages, "write_cam_result", lambda out, r: out.write_json("summary.json", {}) or "line")
    assert main(["cam", str(f), "-o", str(tmp_path / "o")]) == 3
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["failure.json", "summary.json"]
    assert "misses the prescribed waveform" in capsys.readouterr().err


def test_a_failed_search_writes_failure_json_with_its_stage(tmp_path, capsys, monkeypatch):
    """Issue 27 item 17: optimize's failure.json had no `stage` key, though the docs promise one."""
    from types import SimpleNamespace

    result = SimpleNamespace(success=False, exit_status="Infeasible_Problem_Detected", message="no feasible start",
                             violated=lambda: [], design=None, constraints=[], iterations=3, starts=1)
    import optdesign.design.optimize as design_optimize  # where the command's Study finds the stage

    monkeypatch.setattr(design_optimize, "optimize",
                        lambda problem, *searched: SimpleNamespace(result=result, problem=problem, choices=None))
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2}))
    assert main(["optimize", str(f), "-o", str(tmp_path / "o")]) == 3
    rec = json.loads((tmp_path / "o" / "failure.json").read_text())
    assert list(rec)[:4] == ["problem", "success", "stage", "message"], rec
    assert (rec["stage"], rec["message"], rec["exit_status"]) == ("optimize", "no feasible start",
                                                                  "Infeasible_Problem_Detected")
    assert "no feasible start (details:" in capsys.readouterr().err
