"""A failure that names a constraint also names the settings that relax it;
zero tolerances say that nothing limits the yield."""

import json

import yaml

from optdesign.cli import main
from optdesign.design.constraints import RELAXED_BY, constraints_for
from optdesign.errors import SolveFailed
from optdesign.report.stages import limited_by
from tests.conftest import TABLE2


def test_every_constraint_names_settings_that_exist_in_the_problem_file(ye2023):
    for c in constraints_for(ye2023):
        assert c.relaxed_by, c.name
        for setting in c.relaxed_by:
            section, *rest = setting.split(".")
            fields = type(ye2023).model_fields
            assert section in fields, setting
            if rest:
                sub = fields[section].annotation
                sub = getattr(sub, "__args__", (sub,))[0]  # Stroke | None
                assert rest[0] in sub.model_fields, setting


def test_a_newcomers_wingtip_failure_names_redundancy_and_stroke_tolerance(tmp_path, capsys, monkeypatch):
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"name": "p", "design": TABLE2}))

    import optdesign.design.optimize as design_optimize  # where the command's Study finds the stage

    def fail(problem, *searched):
        raise SolveFailed("p: no feasible design from 8 starts; worst: wingtip_clearance by 9.161 deg")

    monkeypatch.setattr(design_optimize, "optimize", fail)
    assert main(["optimize", str(f), "-o", str(tmp_path / "o")]) == 3
    err = capsys.readouterr().err
    assert "settings that relax it: wingtip_clearance: wing.redundancy, stroke.tolerance_deg" in err, err
    assert len(err.strip().splitlines()) == 1
    # the line ends with where the record is (docs/cli.md; found by a hostile user in the other order)
    assert err.strip().endswith(f"(details: {tmp_path / 'o' / 'failure.json'})"), err
    assert json.loads((tmp_path / "o" / "failure.json").read_text())["success"] is False
    assert set(RELAXED_BY) >= {"wingtip_clearance", "stroke_min", "collision"}


def test_zero_tolerances_do_not_name_a_limiting_constraint(ye2023):
    from optdesign.pipeline import with_settings

    zero = with_settings(ye2023, tolerances={"r0": 0, "r1": 0, "r3": 0, "d": 0, "L": 0})
    rec = {"yield": 1.0, "limiting": {"name": "closes"}, "most_influential": ["r0", "r1"]}
    assert "closes" not in limited_by(zero, rec) and "every tolerance is zero" in limited_by(zero, rec)
    assert "no build fails" in limited_by(ye2023, rec)
    assert "limited by stroke_max" in limited_by(ye2023, {**rec, "yield": 0.9, "limiting": {"name": "stroke_max"}})
