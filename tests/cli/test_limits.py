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
    for section, field, limit in (("Cam", "nodes", limits.CAM_NODES), ("RobustSettings", "nodes", limits.CAM_NODES),
                                  ("Cam", "harmonics", limits.CAM_HARMONICS),
                                  ("Cam", "march_steps", limits.MARCH_STEPS),
                                  ("Solver", "nodes", limits.SOLVER_NODES), ("Solver", "starts", limits.SOLVER_STARTS)):
        prop = defs[section]["properties"][field]
        assert (prop["minimum"], prop["maximum"]) == (limit.lower, limit.upper), (section, field)


def test_the_node_count_rule_has_one_home(ye2023):
    """Even, and at least limits.FEWEST_NODES, for the cam's nodes, the co-design's and the loads'
    collocation: the library's own checks say it as limits.py does (they said 'even and >= 16')."""
    from optdesign.cam.run import cam_spec
    from optdesign.errors import UserError
    from optdesign.loads.run import solve_loads
    from optdesign.problem import design_of

    assert limits.CAM_NODES.lower == limits.LOADS_NODES.lower == limits.FEWEST_NODES
    assert limits.CAM_NODES.even and limits.LOADS_NODES.even
    with pytest.raises(UserError, match="--nodes: must be between 16 and 4000, got 14"):
        cam_spec(ye2023, design_of(ye2023), 14)
    with pytest.raises(UserError, match="--nodes: must be even, got 17"):
        cam_spec(ye2023, design_of(ye2023), 17)
    with pytest.raises(UserError, match="loads.operating.nodes: must be even, got 41"):
        solve_loads(ye2023, None, None, nodes=41)


# Peak RSS of one cam (build and solve), measured on ye2023 with /tmp scripts
# at ab1560f (nodes, harmonics, MB); 360/30 from issue 27 (2.0 GB).
MEASURED_CAM_MB = [(360, 6, 258), (360, 12, 499), (360, 20, 926), (720, 6, 397), (120, 24, 870), (360, 30, 2000)]


@pytest.mark.parametrize("nodes, harmonics, mb", MEASURED_CAM_MB)
def test_the_cam_memory_estimate_lies_above_each_measured_peak(nodes, harmonics, mb):
    assert mb <= limits.cam_memory_mb(nodes, harmonics) <= 1.5 * mb


@pytest.mark.parametrize("setting, args, message", [
    ("cam: {harmonics: 120}", [], "cam.harmonics: a cam of 120 harmonics at 360 nodes would need about"),
    ("cam: {harmonics: 60}", [], "cam.harmonics: a cam of 60 harmonics at 360 nodes would need about"),
    ("cam: {harmonics: 20}", ["--nodes", "4000"], "--nodes: a cam of 20 harmonics at 4000 nodes would need about"),
    ("robust: {nodes: 4000}\ncam: {harmonics: 20}", [], "robust.nodes: a cam of 20 harmonics at 4000 nodes"),
])
def test_a_cam_beyond_the_memory_limit_is_refused_before_any_work(tmp_path, capsys, setting, args, message):
    """Issue 27 item 1: at cam.harmonics 120 a cam reached 18.5 GB of 23 GB, still running at 600 s."""
    f = tmp_path / "p.yaml"
    f.write_text(_with(YE.read_text(), setting))
    assert main(["cam", str(f), *args, "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "o").exists()


def _with(text, setting):
    """ye2023's file with the sections of ``setting`` updated."""
    import yaml

    data = yaml.safe_load(text)
    for key, value in yaml.safe_load(setting).items():
        data[key] = {**data.get(key, {}), **value}
    return yaml.safe_dump(data)


def test_the_default_cam_is_well_inside_the_memory_limit():
    assert limits.cam_memory_mb(360, 6) < limits.CAM_MEMORY_MB / 10


def test_a_curvature_radius_beyond_the_default_envelope_names_the_field_the_file_sets():
    """Issue 27 item 17: min_radius_of_curvature 5 blamed cam.max_radius, which the file never sets."""
    from optdesign.cam.run import cam_spec
    from optdesign.errors import UserError
    from optdesign.problem import load_problem
    from optdesign.problem.load import design_of

    p = load_problem(YE)
    p = p.model_copy(update={"manufacturing": p.manufacturing.model_copy(update={"min_radius_of_curvature": 5.0}),
                             "cam": p.cam.model_copy(update={"max_radius": None})})
    with pytest.raises(UserError, match=r"^manufacturing\.min_radius_of_curvature: 5 mm is more than the cam's"):
        cam_spec(p, design_of(p))
