"""One stated limit per size, shared by the schema and the options; beyond it exit 2."""

import pytest

from optdesign import limits
from optdesign.cli import main
from optdesign.problem.schema import Problem
from tests.conftest import PROBLEMS

YE = PROBLEMS / "ye2023.yaml"


@pytest.mark.parametrize("args,message", [
    (["cam", str(YE), "--nodes", "0"], "--nodes: must be between 16 and 4000, got 0"),  # was 360, silently
    (["cam", str(YE), "--nodes", "1000000"], "--nodes: must be between 16 and 4000"),  # ran for ever
    (["cam", str(YE), "--nodes", "101"], "--nodes: must be even, got 101"),
    (["simulate", str(YE), "--points", "1000000000"], "--points: must be between 8 and 100000"),  # MemoryError
    (["sweep", str(YE), "--param", "d", "--values", "9:11:1000000000"], "COUNT: must be between 2 and 1000"),
    (["sweep", str(YE), "--param", "d", "--values", "9:11:3", "--points", "100000"],
     "--points: must be between 8 and 3600"),
])
def test_sizes_beyond_their_limit_exit_2_before_any_work(tmp_path, capsys, args, message):
    assert main([*args, "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1, err
    assert list(tmp_path.iterdir()) == []


def test_the_schema_states_the_same_limits_as_the_options():
    defs = Problem.model_json_schema()["$defs"]
    for section, field, limit in (("Cam", "nodes", limits.CAM_NODES), ("Cam", "harmonics", limits.CAM_HARMONICS),
                                  ("Cam", "march_steps", limits.MARCH_STEPS),
                                  ("Solver", "nodes", limits.SOLVER_NODES), ("Solver", "starts", limits.SOLVER_STARTS)):
        prop = defs[section]["properties"][field]
        assert (prop["minimum"], prop["maximum"]) == (limit.lower, limit.upper), (section, field)
