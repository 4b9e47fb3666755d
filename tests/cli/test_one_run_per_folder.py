"""One lock per results folder: a second run into a folder that is being
written is refused before any work, never silently the later commit."""

import yaml

from optdesign.cli import main
from optdesign.output import OutputDir
from tests.conftest import TABLE2


def test_a_second_run_into_a_folder_being_written_is_refused(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2}))
    target = tmp_path / "same"
    with OutputDir(target) as first:  # e.g. an optimize still running
        first.write_json("summary.json", {"first": True})
        assert main(["simulate", str(f), "--points", "64", "-o", str(target)]) == 2
        err = capsys.readouterr().err
        assert "another optdesign run is writing it" in err and len(err.strip().splitlines()) == 1, err
    assert (target / "summary.json").read_text().strip() == '{\n  "first": true\n}'.strip()
    assert main(["simulate", str(f), "--points", "64", "-o", str(target)]) == 0  # free again
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.yaml", "same"]  # no lock file left


def test_a_run_into_a_subfolder_of_a_folder_being_written_is_refused(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2}))
    with OutputDir(tmp_path / "r" / "p"):  # run-all on problem p
        assert main(["simulate", str(f), "--points", "64", "-o", str(tmp_path / "r" / "p" / "sub")]) == 2
        assert "another optdesign run is writing it" in capsys.readouterr().err


def test_a_run_two_levels_inside_a_folder_being_written_is_refused(tmp_path, capsys):
    """Found by a hostile user: simulate -o RUNNING/notes/run1 exited 0 while an
    optimize wrote RUNNING, whose commit then deleted notes/ with it."""
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2}))
    with OutputDir(tmp_path / "oc"):  # an optimize still running
        for deep in ("notes/run1", "notes/a/b/run1"):
            assert main(["simulate", str(f), "--points", "64", "-o", str(tmp_path / "oc" / deep)]) == 2
            err = capsys.readouterr().err
            assert "another optdesign run is writing it" in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "oc" / "notes").exists()


def test_no_lock_file_is_left_in_the_working_folder(tmp_path, monkeypatch):
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2}))
    monkeypatch.chdir(tmp_path)
    with OutputDir(tmp_path / "r" / "p"):  # a run in progress: the results root gets no lock beside it
        assert sorted(p.name for p in tmp_path.iterdir()) == ["p.yaml", "r"]
    assert main(["simulate", "p.yaml", "--points", "64", "--results", "r"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.yaml", "r"]
    assert sorted(p.name for p in (tmp_path / "r").iterdir()) == ["p"]


def test_a_folder_of_another_problems_results_is_refused(tmp_path, capsys):
    """Found by a hostile user: simulate of problem B into problem A's optimize
    folder exited 0, keeping A's design.json and report beside B's kinematics."""
    for name in ("a", "b"):
        (tmp_path / f"{name}.yaml").write_text(yaml.safe_dump({"name": name, "design": TABLE2}))
    target = tmp_path / "out"
    assert main(["simulate", str(tmp_path / "a.yaml"), "--points", "64", "-o", str(target)]) == 0
    before = {p.name: p.read_bytes() for p in target.iterdir() if p.is_file()}
    capsys.readouterr()
    assert main(["simulate", str(tmp_path / "b.yaml"), "--points", "64", "-o", str(target)]) == 2
    err = capsys.readouterr().err
    assert "holds the results of problem 'a'" in err and len(err.strip().splitlines()) == 1, err
    assert {p.name: p.read_bytes() for p in target.iterdir() if p.is_file()} == before
    assert main(["simulate", str(tmp_path / "a.yaml"), "--points", "64", "-o", str(target)]) == 0  # its own: fine
