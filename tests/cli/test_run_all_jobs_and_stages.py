"""run-all -j N (a process pool, the same bytes whatever N) and --stages."""

import signal

import pytest
import yaml

from optdesign import options
from optdesign.cli import main
from optdesign.pipeline import STAGE_NAMES, STEPS, steps_named
from optdesign.pipeline import runall as run_all_module
from tests.conftest import PROBLEMS, assert_same_outputs


def test_an_unknown_stage_is_exit_2_with_one_line_before_any_work(tmp_path, capsys):
    assert main(["run-all", str(PROBLEMS), "--results", str(tmp_path / "r"), "--stages", "optimize,cma"]) == 2
    err = capsys.readouterr().err
    assert "--stages optimize,cma: unknown stage cma" in err and len(err.strip().splitlines()) == 1, err
    assert list(tmp_path.iterdir()) == []


def test_the_steps_are_one_table_and_stages_keep_its_order():
    assert [s.name for s in STEPS] == list(STAGE_NAMES)
    assert [s.name for s in steps_named("loads,optimize")] == ["optimize", "loads"]
    assert all(s.writes for s in STEPS)  # each says what it writes, so a partial pass keeps the rest


def test_a_worker_runs_under_the_options_it_is_given(tmp_path, monkeypatch):
    seen = []
    monkeypatch.setattr(run_all_module, "run_problem",
                        lambda path, root, steps: seen.append(options.current()) or ["line"])
    try:
        lines, exc, committed = run_all_module._worker_task("p.yaml", str(tmp_path), ["optimize"],
                                                            options.Options(verbose=True, progress=False))
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    assert (lines, exc) == (["line"], None)
    assert seen[0].verbose is True and seen[0].progress is False


def small_problems(folder):
    folder.mkdir()
    data = yaml.safe_load((PROBLEMS / "ye2023.yaml").read_text())
    data["solver"].update(starts=1, nodes=30)
    data["tolerances"].update(samples=500)
    for name, target in (("a", 150.0), ("b", 155.0)):
        data.update(name=name, plots=[["r1", "r3"]])
        data["stroke"]["target_deg"] = target
        (folder / f"{name}.yaml").write_text(yaml.safe_dump(data))


@pytest.mark.slow
def test_run_all_gives_the_same_bytes_with_one_or_two_workers(tmp_path, capsys):
    small_problems(tmp_path / "problems")
    outs = {}
    for jobs in ("1", "2"):
        assert main(["run-all", str(tmp_path / "problems"), "--results", str(tmp_path / f"r{jobs}"),
                     "-j", jobs, "--stages", "optimize"]) == 0
        outs[jobs] = capsys.readouterr().out
    assert_same_outputs(tmp_path / "r1", tmp_path / "r2")
    assert outs["1"] == outs["2"] and outs["1"].index("a:") < outs["1"].index("b:")
