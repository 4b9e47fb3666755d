"""What a command owns is checked inside its subfolders too, a set restored
after a kill is checked like any other, and a full disk keeps a failure's
reason (issue 27, items 2-4, 17 and the leftovers)."""

import errno
import os

import pytest

from optdesign.errors import SolveFailed, UserError
from optdesign.output import OLD
from optdesign.pipeline import WRITES, results_folder
from optdesign.pipeline.outputs import failing_with_record


def fill(folder, names):
    for rel in names:
        (folder / rel).parent.mkdir(parents=True, exist_ok=True)
        (folder / rel).write_text(f"{rel}\n")


def optimize_set(folder):
    fill(folder, ["design.json", "summary.json", "baseline/summary.json", "baseline/kinematics.csv"])


@pytest.mark.parametrize("command", ["optimize", "run-all"])
def test_a_users_file_in_an_owned_subfolder_is_refused_not_deleted(tmp_path, command):
    """Item 2: OUT/baseline/n.txt was deleted by a rerun of optimize, exit 0."""
    target = tmp_path / "OUT"
    optimize_set(target)
    (target / "baseline" / "n.txt").write_text("mine\n")
    if command == "optimize":
        with pytest.raises(UserError, match=r"baseline/n\.txt, which this command does not write"):
            with results_folder(command, target):
                pass
    else:
        from optdesign.pipeline.runall import INSIDE, MARKERS, STEPS, OutputDir, _keep

        with pytest.raises(UserError, match=r"baseline/n\.txt"):
            with OutputDir(target, keep=_keep(STEPS), owns=WRITES["run-all"].files, ours=MARKERS, inside=INSIDE):
                pass
    assert (target / "baseline" / "n.txt").read_text() == "mine\n"


def test_the_owned_subfolder_is_still_replaced_when_it_holds_only_its_files(tmp_path):
    target = tmp_path / "OUT"
    optimize_set(target)
    with results_folder("optimize", target) as out:
        out.write_json("baseline/summary.json", {"new": True})
    assert sorted(p.name for p in (target / "baseline").iterdir()) == ["summary.json"]


@pytest.mark.parametrize("command, inner, parent_files", [
    ("cam", "sequential", ["codesign.json", "sequential/profile.csv"]),  # cam -o CD/sequential
    ("simulate", "baseline", ["design.json", "baseline/summary.json", "baseline/kinematics.csv"]),
])
def test_no_command_writes_into_another_commands_subfolder(tmp_path, command, inner, parent_files):
    """Item 3: cam -o CD/sequential overwrote the co-design's sequential
    profile; simulate -o OUT/baseline rewrote optimize's baseline/."""
    fill(tmp_path / "R", parent_files)
    with pytest.raises(UserError, match=rf"is the {inner}/ subfolder of the results in"):
        with results_folder(command, tmp_path / "R" / inner):
            pass
    assert all((tmp_path / "R" / f).read_text() == f"{f}\n" for f in parent_files)


def test_a_set_restored_after_a_kill_is_checked_before_it_is_replaced(tmp_path):
    """Item 4: loads -o X killed between its two renames, then simulate -o X: exit 0, loads.csv gone."""
    old = tmp_path / f"{OLD}4194000-0abc1234-X"  # the killed run's old set, moved aside; X itself missing
    fill(old, ["loads.csv", "summary.json", "loads.pdf"])
    with pytest.raises(UserError, match=r"holds loads\.csv"):
        with results_folder("simulate", tmp_path / "X"):
            pass
    assert (tmp_path / "X" / "loads.csv").read_text() == "loads.csv\n"  # put back, and kept


def test_an_output_path_ending_in_dot_dot_is_one_line_before_any_work(tmp_path):
    """Item 17: -o DIR/baseline/.. did all the work, then failed with a 4 KB message."""
    with pytest.raises(UserError, match=r"ends in '\.\.'; name the folder itself"):
        results_folder("simulate", tmp_path / "DIR" / "baseline" / "..")


def test_a_full_disk_keeps_the_reason_of_the_failure(tmp_path, monkeypatch):
    """Leftover of issue 26: on a full disk the infeasibility reason was lost (exit 2, disk only)."""
    real = os.rename

    def full(src, dst):
        if OLD in str(dst) or "failure" in str(src):
            raise OSError(errno.ENOSPC, "No space left on device", str(src))
        return real(src, dst)

    target = tmp_path / "cam-optimum"
    fill(target, ["summary.json"])
    monkeypatch.setattr(os, "rename", full)
    with pytest.raises(SolveFailed) as got:
        with results_folder("cam", target) as out, failing_with_record(out, "p", "cam"):
            raise SolveFailed("p: min_radius_of_curvature violated by 0.2 mm")
    text = str(got.value)
    assert "min_radius_of_curvature violated by 0.2 mm" in text and "No space left on device" in text, text
    assert "details:" not in text  # the record was not written
    assert (target / "summary.json").read_text() == "summary.json\n"


def test_a_non_finite_figure_is_exit_3_not_infinity_in_a_json_file(tmp_path, capsys):
    """Issue 27 item 9: loads.motor.kt 1e-300 printed 'RMS current inf mA' and wrote Infinity into summary.json."""
    import yaml

    from optdesign.cli import main
    from tests.conftest import PROBLEMS

    data = yaml.safe_load((PROBLEMS / "ye2023.yaml").read_text())
    data["loads"]["motor"]["kt"] = 1e-300
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump(data))
    assert main(["loads", str(f), "-o", str(tmp_path / "o")]) == 3
    err = capsys.readouterr()
    assert "summary.json: current_rms_mA came out inf, not a finite number" in err.err, err.err
    assert err.out == "" and err.err.count("\n") == 1, err
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["failure.json"]
