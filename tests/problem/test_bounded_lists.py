"""Every list has a stated length, and loads.string.smoothing_um a range
(issue 27, items 5 and 6)."""


import pytest
import yaml

from optdesign.cli import main
from tests.conftest import PROBLEMS

YE = PROBLEMS / "ye2023.yaml"


def _file(tmp_path, change):
    data = yaml.safe_load(YE.read_text())
    change(data)
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump(data))
    return f


@pytest.mark.parametrize("change, message", [
    (lambda d: d.update(plots=[["r1", "r3"]] * 13), "plots: List should have at most 12 items"),
    (lambda d: d["cam"].update(designs=["optimum"] * 4), "cam.designs: List should have at most 3 items"),
    (lambda d: d["loads"]["string"].update(smoothing_um=1e-300),
     "loads.string.smoothing_um: Input should be greater than or equal to 0.01"),
    (lambda d: d["loads"]["string"].update(smoothing_um=1e300),
     "loads.string.smoothing_um: Input should be less than or equal to 100"),
])
def test_lists_and_the_smoothing_width_have_stated_limits(tmp_path, capsys, change, message):
    assert main(["simulate", str(_file(tmp_path, change)), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err


def test_plots_through_one_alias_are_refused_at_once(tmp_path, capsys):
    """A 4 MiB file held a million plots through one alias: 14 s to validate, 19 CPU-hours to run.
    Here 20,000 (PyYAML reads 200,000 in seconds: the list's length is refused the same way)."""
    f = _file(tmp_path, lambda d: d.pop("plots", None))
    f.write_text(f.read_text() + "plots: [&a [r1, r3], " + "*a, " * 20_000 + "*a]\n")
    assert main(["simulate", str(f), "-o", str(tmp_path / "o")]) == 2  # no timed assert: shared machines are noisy
    assert "plots: List should have at most 12 items" in capsys.readouterr().err
