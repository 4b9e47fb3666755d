"""Every float option is finite and within stated limits; frequency, voltage,
string stiffness and the node counts have limits in limits.py that the schema
states too (issue 16, defects 6-8, and the leftovers: quoted numbers, 1e300 in
a waveform, the sample limit). Beyond them: exit 2, one line, nothing written."""

import pytest
import yaml

from optdesign import limits
from optdesign.cli import main
from optdesign.problem.schema import Problem
from tests.conftest import PROBLEMS, TABLE2

YE = str(PROBLEMS / "ye2023.yaml")


@pytest.mark.parametrize("args,message", [
    (["loads", YE, "--frequency", "nan"], "--frequency: must be a finite number between 0.5 and 100 Hz, got nan"),
    (["loads", YE, "--frequency", "inf"], "--frequency: must be a finite number"),
    (["loads", YE, "--frequency", "0.01"], "--frequency: must be between 0.5 and 100 Hz, got 0.01"),  # hung
    (["loads", YE, "--voltage", "nan"], "--voltage: must be a finite number"),
    (["loads", YE, "--voltage=-inf"], "--voltage: must be a finite number"),
    (["loads", YE, "--voltage", "1e6"], "--voltage: must be between 0.001 and 24 V"),
    (["loads", YE, "--sweep-frequency", "1e-9:1e-8:2"], "START: must be between 0.5 and 100 Hz"),  # ran 10 min
    (["loads", YE, "--sweep-frequency", "10:nan:3"], "need finite START != STOP"),
    (["cam", YE, "--waveform-tolerance", "nan"], "--waveform-tolerance must be in (0, 180] deg"),
    (["yield", YE, "--samples", "10000000"], "--samples: must be between 100 and 1000000"),  # 10 GB
    (["yield", YE, "--keep-samples", "-1"], "--keep-samples: must be between 0 and 1000000"),
    (["sweep", YE, "--param", "d", "--values", "nan:11:3"], "need finite START != STOP"),
])
def test_float_and_size_options_beyond_their_limits_exit_2(tmp_path, capsys, args, message):
    assert main([*args, "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1, err
    assert list(tmp_path.iterdir()) == []


def variant(tmp_path, **sections):
    data = {"name": "p", "design": dict(TABLE2)}
    for key, value in sections.items():
        data[key] = value
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump(data))
    return f


@pytest.mark.parametrize("sections,field", [
    ({"loads": {"operating": {"nodes": 17}}}, "loads.operating.nodes: Input should be a multiple of 2"),
    ({"cam": {"nodes": 17}}, "cam.nodes: Input should be a multiple of 2"),
    ({"loads": {"string": {"stiffness": 1e9}}}, "loads.string.stiffness: Input should be less than or equal to"),
    ({"loads": {"operating": {"frequency_hz": 0.01}}}, "loads.operating.frequency_hz"),
    ({"loads": {"operating": {"voltage": 1000.0}}}, "loads.operating.voltage"),
    ({"design": {**TABLE2, "r0": "1.7"}}, "design.r0: Value error, must be a number, not text"),
    ({"solver": {"starts": "8"}}, "solver.starts: Value error, must be a number"),
])
@pytest.mark.parametrize("command", ["simulate", "loads"])
def test_every_command_refuses_a_field_beyond_its_limit_naming_the_file(tmp_path, capsys, sections, field, command):
    """Defect 8: nodes 17 passed simulate's schema; loads refused it without the file."""
    f = variant(tmp_path, **sections)
    assert main([command, str(f), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert f"{f}: {field}" in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "o").exists()


def test_the_schema_states_the_physical_limits_and_the_even_node_counts():
    defs = Problem.model_json_schema()["$defs"]
    for section, field, limit in (("Operating", "frequency_hz", limits.LOADS_FREQUENCY),
                                  ("Operating", "voltage", limits.LOADS_VOLTAGE),
                                  ("StringLoad", "stiffness", limits.STRING_STIFFNESS),
                                  ("Operating", "nodes", limits.LOADS_NODES),
                                  ("Cam", "nodes", limits.CAM_NODES)):
        prop = defs[section]["properties"][field]
        assert (prop["minimum"], prop["maximum"]) == (limit.lower, limit.upper), (section, field)
    assert defs["Operating"]["properties"]["nodes"]["multipleOf"] == 2
    assert defs["Cam"]["properties"]["nodes"]["multipleOf"] == 2


def test_a_float_limit_refuses_nan_and_infinities():
    for bad in (float("nan"), float("inf"), -float("inf")):
        with pytest.raises(Exception, match="finite"):
            limits.LOADS_FREQUENCY.check(bad, "f")
    assert limits.LOADS_FREQUENCY.check(10.0, "f") == 10.0


def test_no_allowed_sample_count_needs_more_than_2_gb():
    """1,000,000 builds measured about 1.0 GB (issue 16); the limit stays there."""
    assert limits.YIELD_SAMPLES.upper <= 1_000_000


def test_a_waveform_of_huge_values_is_exit_2_not_an_ipopt_failure(tmp_path, capsys):
    w = tmp_path / "w.csv"
    rows = ["alpha_deg,flap_deg"] + [f"{a},{1e300 if a == 90 else 10.0}" for a in range(0, 360, 10)]
    w.write_text("\n".join(rows) + "\n")
    assert main(["cam", YE, "--waveform", str(w), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "flap_deg must lie in [-360, 360] deg, got 1e+300" in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("args,message", [
    (["loads", YE, "--frequency", "100.0001"], "--frequency: must be between 0.5 and 100 Hz, got 100.0001"),  # 'got 100'
    (["loads", YE, "--frequency", "1_0"], "argument --frequency: '1_0' is not a number"),  # read as 10
    (["simulate", YE, "--points", "1_000"], "argument --points: '1_000' is not a number"),
    (["simulate", YE, "--points", "ten"], "argument --points: 'ten' is not an integer"),
])
def test_float_options_are_shown_unrounded_and_read_without_python_forms(tmp_path, capsys, args, message):
    """Issue 27 item 17."""
    try:
        code = main([*args, "-o", str(tmp_path / "o")])
    except SystemExit as exc:  # argparse's usage error
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1, err


def test_a_voltage_that_drives_the_crank_beyond_the_stated_frequencies_is_exit_3(tmp_path, capsys):
    """Issue 27 item 10: --voltage 24 ran ye2023 at 117.5 Hz, past the stated 0.5-100 Hz, with exit 0."""
    assert main(["loads", YE, "--voltage", "24", "-o", str(tmp_path / "o")]) == 3
    err = capsys.readouterr().err
    assert "crank frequency of 117.5 Hz, beyond the 0.5 to 100 Hz" in err and err.count("\n") == 1, err
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["failure.json"]
