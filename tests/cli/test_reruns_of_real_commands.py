"""Defect 1 of issue 16 end to end: `yield` and `animate` rerun into their own
folders (exit 0 twice, the same bytes), and samples.csv holds --keep-samples rows."""

import json
import shutil

import pytest

from optdesign.cli import main
from tests.conftest import PROBLEMS, assert_same_outputs


@pytest.mark.slow
def test_yield_twice_into_its_default_folder_and_the_kept_samples(tmp_path, capsys):
    f = tmp_path / "ye2023.yaml"
    shutil.copy(PROBLEMS / "ye2023.yaml", f)
    args = ["yield", str(f), "--design", "baseline", "--samples", "300", "--keep-samples", "50",
            "--results", str(tmp_path / "r")]
    assert main(args) == 0
    first = tmp_path / "first"
    shutil.copytree(tmp_path / "r" / "ye2023" / "yield-baseline", first)
    assert main(args) == 0, capsys.readouterr().err
    out = tmp_path / "r" / "ye2023" / "yield-baseline"
    assert_same_outputs(first, out)
    rec = json.loads((out / "yield.json").read_text())
    assert rec["samples"] == 300 and rec["samples_csv_rows"] == 50
    assert len((out / "samples.csv").read_text().splitlines()) == 51  # header and 50 builds


@pytest.mark.slow
def test_animate_twice_into_its_default_folder(tmp_path, capsys):
    f = tmp_path / "ye2023.yaml"
    shutil.copy(PROBLEMS / "ye2023.yaml", f)
    args = ["animate", str(f), "--results", str(tmp_path / "r")]
    assert main(args) == 0
    assert main(args) == 0, capsys.readouterr().err
    assert [p.name for p in (tmp_path / "r" / "ye2023" / "animation-baseline-circle").iterdir()] == ["mechanism.gif"]
