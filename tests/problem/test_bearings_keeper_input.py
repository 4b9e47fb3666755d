"""loads.bearings and loads.phase_keeper (issue 23, Deliver 3): opt-in keys; absent they leave
today's model, and a bad value is one line, exit 2, naming its field."""

import pytest
import yaml

from optdesign.cli import main
from optdesign.loads.params import load_model, operating_points
from optdesign.problem import load_problem
from tests.conftest import PROBLEMS


def test_the_flight_file_turns_both_on_and_the_others_keep_todays_model():
    flight = load_problem(PROBLEMS / "ye2023-flight.yaml")
    for _, m in operating_points(flight):
        assert (m.bearings, m.keeper, m.k_keeper, m.r_keeper, m.s_keeper) == ("per_string", True, 120.0, 1.2, 0.02)
    m = load_model(load_problem(PROBLEMS / "ye2023.yaml"))
    assert (m.bearings, m.keeper, m.keeper_stiffness) == ("shared", False, None)


def _file(tmp_path, loads):
    d = yaml.safe_load((PROBLEMS / "ye2023-flight.yaml").read_text())
    d["loads"].update(loads)
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump(d))
    return f


@pytest.mark.parametrize("loads, message", [
    ({"bearings": "triple"}, "loads.bearings: Input should be 'shared' or 'per_string'"),
    ({"phase_keeper": {"stiffness": 100.0}}, "loads.phase_keeper.radius: required field is missing"),
    ({"phase_keeper": {"stiffness": 0.0, "radius": 1.2}}, "loads.phase_keeper.stiffness: Input should be greater than or equal to 0.1"),
])
def test_a_bad_bearing_or_keeper_is_one_line(tmp_path, capsys, loads, message):
    assert main(["simulate", str(_file(tmp_path, loads)), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
