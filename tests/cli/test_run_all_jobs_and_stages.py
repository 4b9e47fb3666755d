"""run-all -j N (a process pool, the same bytes whatever N) and --stages."""

import re
import signal
import threading
from concurrent.futures import Future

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
    data["tolerances"].update(samples=500, tradeoff_yields=[0.9])  # the bytes, not the curve: one trade-off point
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
        text = capsys.readouterr().out.replace(str(tmp_path / f"r{jobs}"), "RESULTS")
        outs[jobs] = re.sub(r"\(IPOPT [0-9.]+ s\)", "(IPOPT s)", text)  # the one clock in the line
    assert_same_outputs(tmp_path / "r1", tmp_path / "r2")
    assert outs["1"] == outs["2"] and outs["1"].index("a:") < outs["1"].index("b:")  # in file order


@pytest.mark.slow
def test_ctrl_c_during_a_pool_run_gives_130_and_nothing_new(tmp_path):
    import subprocess
    import sys
    import time

    from tests.conftest import ROOT

    small_problems(tmp_path / "problems")
    results = tmp_path / "r"
    p = subprocess.Popen([sys.executable, "-u", "-m", "optdesign", "-v", "run-all", str(tmp_path / "problems"),
                          "--results", str(results), "-j", "2"], cwd=ROOT, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        for line in p.stdout:
            if "iter    objective" in line:
                time.sleep(0.3)
                p.send_signal(signal.SIGINT)  # the parent only, as `kill -INT`; a terminal signals all
                break
        p.stdout.read()
        err = p.stderr.read()
        assert p.wait(timeout=300) == 130, err
    finally:
        if p.poll() is None:
            p.kill()
    assert len(err.strip().splitlines()) == 1 and "interrupted" in err, err
    assert not results.exists(), sorted(results.rglob("*"))  # not even the results root it made


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_two_files_of_one_name_are_exit_2_before_any_work(tmp_path, capsys, monkeypatch, jobs):
    """They would write one folder: -j 1 let the later overwrite the earlier,
    -j 2 blamed "another run" for the other worker."""
    folder = tmp_path / "problems"
    folder.mkdir()
    text = (PROBLEMS / "ye2023.yaml").read_text()
    (folder / "a.yaml").write_text(text)
    (folder / "a2.yaml").write_text(text)
    (folder / "bad.yaml").write_text("name: [\n")  # reported in its own turn, not here
    ran = []
    monkeypatch.setattr(run_all_module, "run_problem", lambda *a: ran.append(a) or [])
    assert main(["run-all", str(folder), "--results", str(tmp_path / "r"), "-j", jobs]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1, err
    assert "a2.yaml: name 'ye2023' is also" in err and "a.yaml's" in err and "its own name" in err, err
    assert ran == [] and not (tmp_path / "r").exists()


def test_run_all_of_a_file_or_a_missing_folder_says_which(tmp_path, capsys):
    """Found by a hostile user: both said 'no *.yaml problem files'."""
    (tmp_path / "afile").write_text("x")
    for name, message in (("afile", "afile: not a folder"), ("nonexist", "nonexist: no such folder")):
        assert main(["run-all", str(tmp_path / name), "--results", str(tmp_path / "r")]) == 2
        err = capsys.readouterr().err
        assert message in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "r").exists()


def test_a_stage_list_with_an_empty_name_says_so(capsys):
    """Issue 27 item 17: --stages 'optimize,' said '(none given)'."""
    assert main(["run-all", "problems", "--stages", "optimize,"]) == 2
    err = capsys.readouterr().err
    assert "unknown stage (an empty name)" in err and err.count("\n") == 1, err


def test_run_all_skips_hidden_files_and_a_name_too_long_stops_only_its_problem(tmp_path, capsys, monkeypatch):
    """Issue 27 items 8 and 17: run-all ran .hidden.yaml; a name over 255 characters raised a raw
    OSError once the results root existed, and the later problems never ran."""
    folder = tmp_path / "problems"
    folder.mkdir()
    text = (PROBLEMS / "ye2023.yaml").read_text()
    (folder / ".hidden.yaml").write_text(text.replace("name: ye2023", "name: hidden"))
    (folder / "a.yaml").write_text(text.replace("name: ye2023", "name: " + "a" * 300))
    (folder / "b.yaml").write_text(text.replace("name: ye2023", "name: b"))
    (tmp_path / "r").mkdir()
    ran = []
    monkeypatch.setattr(run_all_module, "STEPS", [run_all_module.Step("note", lambda run: ran.append(run.problem.name) or "")])
    assert main(["run-all", str(folder), "--results", str(tmp_path / "r"), "-j", "1"]) == 2
    err = capsys.readouterr().err
    assert ran == ["b"], ran
    assert "a.yaml: name: String should have at most 200 characters" in err and err.count("\n") == 1, err


def test_the_pool_starts_the_longest_problem_first_and_prints_in_file_order(tmp_path, monkeypatch):
    """LPT order: the loaded, catalogue-choosing ye2023-flight is submitted first (left last, it ran alone
    on one core for minutes while the other idled); a file that does not load costs nothing."""
    (tmp_path / "bad.yaml").write_text("name: [unclosed\n")
    files = sorted(PROBLEMS.glob("*.yaml")) + [tmp_path / "bad.yaml"]
    problems = run_all_module._one_folder_each(files, tmp_path)
    order = run_all_module.longest_first(files, problems)
    assert order[0].name == "ye2023-flight.yaml" and order[-1].name == "bad.yaml"
    assert run_all_module.expected_work(problems[PROBLEMS / "ye2023-flight.yaml"]) > 10 * run_all_module.expected_work(
        problems[PROBLEMS / "ye2023.yaml"])
    assert [p.name for p in order[1:-1]] == sorted(p.name for p in order[1:-1])  # ties keep file order

    submitted = []

    class Pool:
        def __init__(self, *a, **k):
            pass

        def submit(self, fn, path, *a):
            submitted.append(path)
            f = Future()
            f.set_result(([path], None, []))
            return f

        def shutdown(self, **k):
            pass

    monkeypatch.setattr(run_all_module, "ProcessPoolExecutor", Pool)
    printed = []
    run_all_module._pool_run(files[:4], problems, tmp_path, STEPS, 2, printed.append)
    assert submitted[0].endswith("ye2023-flight.yaml")
    assert printed == [str(p) for p in files[:4]]


def test_the_pool_is_given_a_problem_only_when_a_worker_is_free(monkeypatch, tmp_path):
    """ProcessPoolExecutor moves each submitted task into its call queue, where a Ctrl-C cannot cancel it:
    with all four submitted at once, a worker went on after the interrupt to run (and commit) a queued
    problem. So at most one task per worker is ever submitted and not done."""
    submitted, running = [], []

    class Pool:
        def __init__(self, workers, **k):
            self.workers = workers

        def submit(self, fn, path, *a):
            assert len(running) < self.workers, (path, running)  # never queued behind a busy worker
            submitted.append(path)
            f = Future()
            running.append((path, f))
            threading.Timer(0.01, lambda: (running.remove((path, f)), f.set_result(([path], None, [])))).start()
            return f

        def shutdown(self, **k):
            pass

    monkeypatch.setattr(run_all_module, "ProcessPoolExecutor", Pool)
    files = sorted(PROBLEMS.glob("*.yaml"))
    printed = []
    outcomes = run_all_module._pool_run(files, run_all_module._one_folder_each(files, tmp_path), tmp_path, STEPS, 2,
                                        printed.append)
    assert sorted(submitted) == [str(p) for p in files] and submitted[0].endswith("ye2023-flight.yaml")
    assert printed == [str(p) for p in files] and [p for p, _ in outcomes] == files


@pytest.mark.slow
def test_ctrl_c_to_run_all_commits_no_problem_that_was_still_queued(tmp_path):
    """Two workers, four problems: the third sat in the pool's call queue. SIGINT to run-all alone (not its
    group) once both workers run a problem (their staging folders exist), before any can finish: nothing is
    written, and no worker goes on to a queued one. (Not while the pool is still starting its workers: a
    worker the forkserver is still unpickling then prints its own traceback, a known defect, issue 27.)"""
    import os
    import subprocess
    import sys
    import time

    env = {**os.environ, "PYTHONPATH": str(PROBLEMS.parent)}
    p = subprocess.Popen([sys.executable, "-m", "optdesign", "run-all", str(PROBLEMS), "--results", str(tmp_path / "r"),
                          "-j", "2"], cwd=PROBLEMS.parent, env=env, text=True, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE)
    for _ in range(1200):  # up to 120 s on a loaded machine
        if len(list((tmp_path / "r").glob(".staging-*"))) >= 2 or p.poll() is not None:
            break
        time.sleep(0.1)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=600)
    assert p.returncode == 130, (p.returncode, err)
    assert "nothing written" in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "r").exists() or not any((tmp_path / "r").iterdir())
