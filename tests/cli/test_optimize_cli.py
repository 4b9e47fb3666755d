import json
import re
import shutil
import subprocess
import sys

import pytest

from optdesign.cli import main
from tests.conftest import PROBLEMS, TEST_SAMPLES, assert_same_outputs, problem_file  # noqa: F401 (problem_file: imported from here too)


@pytest.fixture(scope="module")
def record(ye_fast):
    """design.json of the ye-fast optimum, as optimize writes it (no PDFs drawn)."""
    from optdesign.report.design_report import design_record

    return json.loads(json.dumps(design_record(ye_fast[1]), default=lambda a: a.tolist()))


def test_optimize_writes_the_design_record(record):
    rec = record
    assert rec["success"] is True and rec["exit_status"] == "Solve_Succeeded"
    assert rec["objective"]["name"] == "min_mismatch" and rec["objective"]["value"] > 0
    assert set(rec["design"]) == {"r0", "r1", "r3", "d", "L"}
    for key in ("stroke_deg", "stuck_slack_peak_um", "tolerance_mm"):
        assert isinstance(rec[key], float)
    for row in rec["constraints"]:
        assert {"name", "equation", "value", "bound", "margin", "active"} <= set(row)
    assert {"iterations", "starts"} <= set(rec["solver"]) and "time_s" not in rec["solver"]
    assert rec["baseline"]["design"] == {"r0": 1.7, "r1": 1.2, "r3": 1.9, "d": 10.15, "L": 34.7}
    assert rec["baseline"]["stuck_slack_peak_um"] > rec["stuck_slack_peak_um"]


@pytest.mark.slow
def test_optimize_writes_report_regions_and_kinematics(run_all_folder):
    _, out, _ = run_all_folder  # run-all's optimize step: the optimize command's writer (below: its bytes)
    names = {p.name for p in out.iterdir()}
    assert {"design.json", "tradeoff.csv", "report.pdf", "kinematics.csv", "kinematics.pdf", "summary.json", "figure5_replica.pdf",
            "region_r1_r3.pdf", "region_r0_r1.pdf", "region_r0_d.pdf", "baseline"} <= names
    base = json.loads((out / "baseline" / "summary.json").read_text())
    assert base["which_design"] == "baseline" and base["design"]["r0"] == 1.7
    assert (out / "baseline" / "kinematics.csv").exists()
    assert all((out / n).read_bytes()[:5] == b"%PDF-" for n in names if n.endswith(".pdf"))
    opt = json.loads((out / "summary.json").read_text())
    assert opt["which_design"] == "optimum"
    assert opt["stuck_slack_peak_um"] == pytest.approx(json.loads((out / "design.json").read_text())["stuck_slack_peak_um"])


def test_optimize_writes_the_robust_design_and_its_tradeoff(record, ye_fast):
    from optdesign.report.robust_report import tradeoff_columns

    rob = record["robust"]
    assert rob["success"] is True and rob["yield"]["yield"] >= rob["target_yield"] == 0.95
    assert rob["yield"]["samples"] == TEST_SAMPLES and rob["backoff_k"] > 0
    assert rob["nominal_optimum_yield"]["yield"] < 0.5 < rob["baseline_yield"]["yield"] < rob["yield"]["yield"]
    cols = tradeoff_columns(ye_fast[1].robust)  # what tradeoff.csv holds, one row per target
    rows = [dict(zip(cols, map(float, row))) for row in zip(*cols.values())]
    yields = [float(r["yield"]) for r in rows]
    # targets 50 ... 99.9 %, each met within the bracket's tolerance (quick sample: 5000 builds)
    assert len(rows) >= 6 and 0.5 <= min(yields) <= 0.55 and max(yields) >= 0.999
    assert all(float(r["yield"]) >= float(r["target_yield"]) for r in rows)  # each point judged by Monte Carlo
    peaks = [float(r["stuck_slack_peak_um"]) for r in rows]
    assert peaks == sorted(peaks)  # more yield costs peak stuck/slack


@pytest.mark.slow
def test_two_runs_give_identical_bytes_and_a_success_clears_a_stale_failure(run_all_folder, tmp_path):
    """A second run (the optimize command over the session's run-all folder)
    rewrites optimize's files byte for byte, keeps cam-*/ and loads-*/ as
    they were, and a success clears the failure.json of a failed run."""
    problems, out, _ = run_all_folder
    shutil.copytree(out, tmp_path / "ye-fast")
    (tmp_path / "ye-fast" / "failure.json").write_text("{}\n")  # what a failed run left
    assert main(["optimize", str(problems / "ye-fast.yaml"), "--results", str(tmp_path)]) == 0
    assert not (tmp_path / "ye-fast" / "failure.json").exists()
    assert_same_outputs(out, tmp_path / "ye-fast")


def test_infeasible_problem_exits_3_names_the_constraint_and_keeps_old_results(tmp_path, capsys):
    out = tmp_path / "results" / "ye-fast"  # an old set of optimize's files (a later success clears
    for rel in ("design.json", "summary.json", "baseline/summary.json"):  # failure.json: the slow
        (out / rel).parent.mkdir(parents=True, exist_ok=True)  # test_two_runs_give_identical_bytes...)
        (out / rel).write_text(f"{rel}\n")
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    (tmp_path / "bad").mkdir()
    bad = problem_file(tmp_path / "bad", **{"wing.redundancy": 0.7})
    code = main(["optimize", str(bad), "--results", str(tmp_path / "results")])
    assert code == 3
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert re.search(r"wingtip_clearance \(Eqs. 7-8: .*\) violated by 18\.66 deg", err)
    after = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file() and p.name != "failure.json"}
    assert after == before
    failure = json.loads((out / "failure.json").read_text())
    assert failure["success"] is False
    assert [v["name"] for v in failure["violated"]] == ["wingtip_clearance"]
    assert failure["violated"][0]["amount"] == pytest.approx(18.66, abs=0.01)


MALFORMED = [
    ("missing", None, "cannot read problem file"),
    ("syntax", "name: [x\n", "YAML syntax error at line"),
    ("not-mapping", "- 1\n- 2\n", "top level must be a mapping"),
    ("unknown-key", {"objectiv": "min_width"}, "objectiv: unknown key; did you mean 'objective'?"),
    ("nested-unknown", {"envelope.D_widht": 7}, "envelope.D_widht: unknown key; did you mean 'D_width'?"),
    ("wrong-type", {"solver.starts": "many"}, "solver.starts: Input should be a valid integer"),
    ("missing-required", {"stroke": {"tolerance_deg": 1}}, "stroke.target_deg: required field is missing"),
    ("nan", {"envelope.D_span": float("nan")}, "envelope.D_span: Input should be a finite number"),
    ("inf", {"wing.length": float("inf")}, "wing.length: Input should be a finite number"),
    ("negative", {"envelope.D_width": -7.5}, "envelope.D_width: Input should be greater than 0"),
    ("zero", {"design.r1": 0}, "design.r1: Input should be greater than or equal to 0.000001"),
    ("inverted-bounds", {"bounds.d": {"lower": 12, "upper": 4}}, "bounds.d: Value error, lower (12) must be below upper (4)"),
    ("baseline-outside", {"bounds.r0": {"lower": 2, "upper": 3}}, "design.r0: baseline 1.7 lies outside bounds.r0 [2, 3]"),
    ("bad-objective", {"objective": "fastest"}, "objective: Input should be 'min_mismatch'"),
    ("bad-plot", {"plots": [["r1", "r1"]]}, "plots.0: pair (r1, r1) needs two different variables"),
    ("overlap", {"design.d": 4.0}, "design: roller and bearing circles touch or overlap"),
]


@pytest.mark.parametrize("case,change,message", MALFORMED, ids=[m[0] for m in MALFORMED])
@pytest.mark.parametrize("command", ["optimize", "simulate"])
def test_malformed_input_gets_one_line_exit_2_and_writes_nothing(tmp_path, capsys, case, change, message, command):
    if change is None:
        path = tmp_path / "absent.yaml"
    elif isinstance(change, str):
        path = tmp_path / "p.yaml"
        path.write_text(change)
    else:
        key, value = next(iter(change.items()))
        path = problem_file(tmp_path, **{key: value})
    results = tmp_path / "results"
    assert main([command, str(path), "--results", str(results)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert err.startswith(f"optdesign: error: {path}: ")
    assert message in err, err
    assert not results.exists()


def test_schema_command_prints_the_json_schema(capsys):
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert {"name", "design", "envelope", "wing", "stroke", "bounds", "objective", "solver", "plots"} <= set(schema["properties"])


def test_the_documented_field_table_is_the_generated_one():
    from optdesign.problem.doc import DOC, table

    assert DOC == PROBLEMS.parent / "docs" / "problem-file.md"
    assert table() in DOC.read_text(), "docs/problem-file.md's field table is stale: run python -m optdesign.problem.doc"


@pytest.mark.slow
def test_no_traceback_and_quiet_solver(tmp_path):
    f = problem_file(tmp_path, **{"wing.redundancy": 0.7})
    proc = subprocess.run([sys.executable, "-m", "optdesign.cli", "optimize", str(f), "--results", str(tmp_path / "r")],
                          capture_output=True, text=True)
    assert proc.returncode == 3
    assert "Traceback" not in proc.stderr and "Ipopt" not in proc.stdout + proc.stderr
    assert "EXIT:" not in proc.stdout
