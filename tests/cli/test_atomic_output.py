"""A results folder is the complete old set or the complete new set at every
instant, or the next run restores one: real subprocesses killed mid-commit."""

import json
import os
import shutil
import signal
import subprocess
import sys

import pytest
import yaml

from optdesign.cli import main
from optdesign.output import SLOW_COMMIT, OutputDir, recover
from tests.conftest import PROBLEMS, ROOT, minimal_file, tree

STEPS = ("staged", "old-moved-aside", "new-in-place", "old-removed")


def cli(args, env=None, **kw):
    return subprocess.Popen([sys.executable, "-m", "optdesign.cli", *args], cwd=ROOT, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env={**os.environ, **(env or {})}, **kw)


def kill_at(args, step, timeout=300):
    """Run the CLI with slowed commits and SIGKILL it once it reports ``step``."""
    p = cli(args, {SLOW_COMMIT: "0.3"})
    try:
        for line in p.stderr:
            if line.strip() == f"optdesign-test: {step}":
                p.send_signal(signal.SIGKILL)
                break
        p.wait(timeout=timeout)
        return p.returncode
    finally:
        if p.poll() is None:
            p.kill()


@pytest.fixture(scope="module")
def two_sets(tmp_path_factory):
    """Reference folders of an old and a new simulate run (they differ in r0)."""
    tmp = tmp_path_factory.mktemp("sets")
    f = minimal_file(tmp)
    for name, r0 in (("old", "1.6"), ("new", "1.7")):
        assert main(["simulate", str(f), "--points", "720", "--set", f"r0={r0}", "-o", str(tmp / name)]) == 0
    # A subfolder that simulate does not write: it carries over (optimize's baseline/ shares the folder).
    for name in ("old", "new"):
        (tmp / name / "baseline").mkdir()
        (tmp / name / "baseline" / "summary.json").write_text("{}\n")
    return f, tree(tmp / "old"), tree(tmp / "new")


@pytest.mark.slow
@pytest.mark.parametrize("step", STEPS)
def test_sigkill_mid_commit_leaves_a_complete_set_after_recovery(tmp_path, two_sets, step):
    f, old, new = two_sets
    target = tmp_path / "results" / "p"
    target.mkdir(parents=True)
    for rel, data in old.items():
        (target / rel).parent.mkdir(parents=True, exist_ok=True)
        (target / rel).write_bytes(data)
    rc = kill_at(["simulate", str(f), "--points", "720", "--set", "r0=1.7", "-o", str(target)], step)
    assert rc == -signal.SIGKILL
    recover(target.parent)  # what the next run does first
    # Killed before the new set took the target's name, the old set comes back; after, the new stays.
    assert tree(target) == (new if step in ("new-in-place", "old-removed") else old), sorted(tree(target))
    assert [p.name for p in target.parent.iterdir()] == ["p"]  # no .staging-* or .old-* left


@pytest.mark.slow
def test_the_next_run_cleans_what_a_killed_run_left(tmp_path, two_sets):
    f, _, new = two_sets
    target = tmp_path / "p"
    kill_at(["simulate", str(f), "--points", "720", "-o", str(target)], "new-in-place")
    (tmp_path / ".staging-999999999-deadbeef-p").mkdir()  # a dead process's staging
    assert main(["simulate", str(f), "--points", "720", "-o", str(tmp_path / "other")]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["other", "p"]
    assert tree(target) == {k: v for k, v in new.items() if not k.startswith("baseline/")}


def test_files_the_new_run_does_not_write_do_not_stay(tmp_path):
    target = tmp_path / "out"
    with OutputDir(target) as out:
        out.write_json("summary.json", {"run": 1})
        out.write_json("region_r0_d.json", {"run": 1})
        out.sub("baseline").write_json("summary.json", {"run": 1})
    with OutputDir(target) as out:
        out.write_json("summary.json", {"run": 2})
        out.sub("baseline").write_json("kinematics.json", {"run": 2})
    assert sorted(tree(target)) == ["baseline/kinematics.json", "summary.json"]


def test_a_failure_record_is_committed_over_the_old_set(tmp_path):
    target = tmp_path / "out"
    with OutputDir(target) as out:
        out.write_json("design.json", {"run": 1})
    with pytest.raises(RuntimeError), OutputDir(target) as out:
        out.write_json("design.json", {"run": 2})
        out.fail_with("failure.json", {"run": 2})
        raise RuntimeError("solve failed")
    assert json.loads((target / "design.json").read_text()) == {"run": 1}
    assert json.loads((target / "failure.json").read_text()) == {"run": 2}


STAGES = ["--stages", "optimize,cam"]  # the design and its cam: what must not mix (loads, co-design: their own tests)


@pytest.mark.slow
def test_an_interrupted_run_all_never_mixes_a_new_design_with_an_old_cam(tmp_path, run_all_folder):
    """run-all commits each problem's folder (design.json, baseline/, cam-*/) as one unit."""
    done_problems, done, _ = run_all_folder  # the old set: the session's one run-all of ye-fast
    folder = tmp_path / "problems"
    folder.mkdir()
    data = yaml.safe_load((done_problems / "ye-fast.yaml").read_text())
    results = tmp_path / "results"
    shutil.copytree(done, results / "ye-fast")
    old = tree(results / "ye-fast")
    data["stroke"]["target_deg"] += 1.0  # a new optimum, so a new cam
    data["plots"] = [["r1", "r3"]]
    data["tolerances"]["tradeoff_yields"] = [0.9]  # one trade-off point: the units matter here, not the curve
    data["tolerances"]["samples"] = 1000  # and few builds, one start: what is committed together is checked, not figures
    data["solver"]["starts"] = 1
    (folder / "ye-fast.yaml").write_text(yaml.safe_dump(data))
    kill_at(["run-all", str(folder), "--results", str(results), *STAGES], "new-in-place")
    recover(results)
    now = tree(results / "ye-fast")
    assert now != old  # the kill came once the new set was in place
    design = json.loads(now["design.json"])["design"]
    assert json.loads(now["cam-optimum/summary.json"])["design"] == design
    assert json.loads(now["baseline/summary.json"])["which_design"] == "baseline"
    assert "region_r0_r1.pdf" not in now and "region_r0_r1.pdf" in old  # the dropped plots pair


@pytest.mark.parametrize("bad", ["file", "under-file", "proc", "empty", "not-ours"])
def test_output_paths_are_checked_before_any_work(tmp_path, capsys, bad):
    f = tmp_path / "p.yaml"
    shutil.copy(PROBLEMS / "ye2023.yaml", f)
    (tmp_path / "a-file").write_text("x")
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("mine")
    out = {"file": tmp_path / "a-file", "under-file": tmp_path / "a-file" / "out", "proc": "/proc/x",
           "empty": "", "not-ours": tmp_path / "mine"}[bad]
    assert main(["optimize", str(f), "-o", str(out)]) == 2  # before a search of many seconds
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "optdesign: error:" in err, err
    assert (tmp_path / "mine" / "notes.txt").read_text() == "mine"


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write into a read-only folder")
def test_a_read_only_output_folder_is_refused_before_any_work(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    shutil.copy(PROBLEMS / "ye2023.yaml", f)
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        assert main(["optimize", str(f), "-o", str(ro / "out")]) == 2
    finally:
        ro.chmod(0o755)


def fill(folder, names):
    for rel in names:
        (folder / rel).parent.mkdir(parents=True, exist_ok=True)
        (folder / rel).write_text(f"{rel}\n")
    return tree(folder)


@pytest.mark.parametrize("case", ["cam-into-problem-folder", "optimize-into-results-root", "sweep-with-notes",
                                  "simulate-into-results-root", "simulate-into-a-codesign-folder"])
def test_a_folder_holding_what_the_command_does_not_write_is_refused_before_any_work(tmp_path, capsys, case):
    """-o one level too high (the problem's folder, the results root) must not wipe other results."""
    f = tmp_path / "p.yaml"
    shutil.copy(PROBLEMS / "ye2023.yaml", f)
    target = tmp_path / "t"
    cmd, names = {
        "cam-into-problem-folder": (["cam"], ["design.json", "report.pdf", "summary.json",
                                              "baseline/summary.json", "cam-baseline/summary.json"]),
        "optimize-into-results-root": (["optimize"], ["ye2023/summary.json", "other/design.json", "NOTES.txt"]),
        "sweep-with-notes": (["sweep", "--param", "r0", "--values", "1.6:1.7:2"], ["sweep.csv", "NOTES.txt"]),
        # simulate shares a problem's folder (test_simulate_keeps_what_shares_a_problems_folder), no other:
        "simulate-into-results-root": (["simulate"], ["ye2023/summary.json", "ye2023/kinematics.csv"]),
        "simulate-into-a-codesign-folder": (["simulate"], ["codesign.json", "profile.csv", "sequential/profile.csv"]),
    }[case]
    before = fill(target, names)
    assert main([*cmd, str(f), "-o", str(target)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "neither writes nor keeps" in err, err
    assert tree(target) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.yaml", "t"]  # no staging left


def test_simulate_keeps_what_shares_a_problems_folder(tmp_path):
    """In RESULTS/<name>/ simulate rewrites its three files and keeps
    optimize's files and every command's subfolder as they were."""
    f = tmp_path / "p.yaml"
    shutil.copy(PROBLEMS / "ye2023.yaml", f)
    target = tmp_path / "t"
    others = ["design.json", "report.pdf", "region_r0_r1.pdf", "baseline/summary.json", "cam-optimum/summary.json",
              "loads-optimum-cam/loads.csv", "codesign/codesign.json", "yield-optimum/yield.json"]
    before = fill(target, [*others, "kinematics.csv"])
    assert main(["simulate", str(f), "--points", "64", "-o", str(target)]) == 0
    now = tree(target)
    assert {k: now[k] for k in before if k != "kinematics.csv"} == {k: v for k, v in before.items() if k != "kinematics.csv"}
    assert now["kinematics.csv"] != before["kinematics.csv"] and "summary.json" in now


def test_a_command_may_replace_its_own_folder_and_keeps_what_it_keeps(tmp_path):
    f = tmp_path / "p.yaml"
    shutil.copy(PROBLEMS / "ye2023.yaml", f)
    target = tmp_path / "s"
    args = ["sweep", str(f), "--param", "r0", "--values", "1.6:1.7:2", "--points", "64", "-o", str(target)]
    assert main(args) == 0
    first = sorted(tree(target))
    assert main(args) == 0
    assert sorted(tree(target)) == first


def test_a_full_disk_is_one_line_exit_2_and_the_old_results_stay(tmp_path, capsys):
    """Simulate on a 64 KiB tmpfs: write_csv hits ENOSPC (the old, smaller set fits)."""
    if os.geteuid() != 0:
        pytest.skip("needs root to mount a tmpfs")
    f = minimal_file(tmp_path)
    tiny = tmp_path / "tiny"
    tiny.mkdir()
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(tiny)], check=True)
    try:
        out = tiny / "s"
        out.mkdir()
        (out / "summary.json").write_text("{}\n")  # an earlier (tiny) set
        capsys.readouterr()
        assert main(["simulate", str(f), "--points", "20000", "-o", str(out)]) == 2
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1 and str(out) in err and "No space left" in err, err
        assert sorted(p.name for p in tiny.iterdir()) == ["s"]  # staging cleaned
        assert tree(out) == {"summary.json": b"{}\n"}
    finally:
        subprocess.run(["umount", str(tiny)], check=True)


def test_an_oserror_from_a_write_is_one_line_exit_2(tmp_path, capsys, monkeypatch):
    """The same without root: a write that fails as a full disk does."""
    import errno

    def full(self, name, columns, fmt="%.10g"):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(self.path(name)))

    f = minimal_file(tmp_path)
    out = tmp_path / "s"
    assert main(["simulate", str(f), "--points", "720", "-o", str(out)]) == 0
    old = tree(out)
    monkeypatch.setattr(OutputDir, "write_csv", full)
    capsys.readouterr()
    assert main(["simulate", str(f), "--points", "720", "--set", "r0=1.6", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.strip() == (f"optdesign: error: {out / 'kinematics.csv'}: cannot write the results: "
                           f"{os.strerror(errno.ENOSPC)}; the old results are unchanged"), err
    assert tree(out) == old
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.yaml", "s"]


def test_a_symlinked_output_folder_is_refused_and_old_links_are_cleaned(tmp_path, capsys):
    f = minimal_file(tmp_path)
    real = tmp_path / "realdir"
    assert main(["simulate", str(f), "--points", "720", "-o", str(real)]) == 0
    before = tree(real)
    (tmp_path / "lnk").symlink_to("realdir")
    capsys.readouterr()
    assert main(["simulate", str(f), "--points", "720", "--set", "r0=1.6", "-o", str(tmp_path / "lnk")]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "symbolic link" in err, err
    assert (tmp_path / "lnk").is_symlink() and tree(real) == before
    # What the old code left for good: an .old- copy that is a link (beside its target), dead owner.
    (tmp_path / ".old-999999999-deadbeef-lnk").symlink_to("realdir")
    recover(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lnk", "p.yaml", "realdir"]
    assert tree(real) == before  # the link went, not the folder it names
