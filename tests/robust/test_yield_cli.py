import csv
import json

import pytest

from optdesign.cli import main
from optdesign.model import Design
from tests import conftest


def problem_file(tmp_path, **tolerances):
    return conftest.problem_file(tmp_path, "ye-yield", **{f"tolerances.{k}": v for k, v in tolerances.items()})


def check_table2_record(rec):
    """What yield.json says of Table 2's design over 3000 builds."""
    assert rec["samples"] == 3000 and rec["which_design"] == "baseline"
    lo, hi = rec["interval_95"]
    assert lo < rec["yield"] < hi
    assert rec["constraint_yields"]["stroke_min"] == pytest.approx(rec["yield"], abs=1e-12)  # Table 2: only it fails
    assert set(rec["percentiles"]) == {"stroke_deg", "stroke_right_deg", "stuck_slack_peak_um", "wingtip_clearance_margin_deg"}
    assert rec["most_influential"] == ["r1", "r0"]  # stroke ~ 112.5 r0 / r1: r1 weighs (r0/r1)^2 = 2x more


@pytest.mark.slow
def test_yield_writes_record_samples_and_plots_and_repeats_exactly(tmp_path):
    f = problem_file(tmp_path)
    for run in ("a", "b"):
        assert main(["yield", str(f), "--design", "baseline", "--samples", "3000", "-o", str(tmp_path / run)]) == 0
    rec = json.loads((tmp_path / "a" / "yield.json").read_text())
    check_table2_record(rec)
    rows = list(csv.DictReader((tmp_path / "a" / "samples.csv").open()))
    assert len(rows) == 3000 and sum(float(r["passed"]) for r in rows) == round(rec["yield"] * 3000)
    assert (tmp_path / "a" / "yield.pdf").read_bytes()[:5] == b"%PDF-"
    for name in ("yield.json", "samples.csv", "yield.pdf"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes(), name


def test_the_yield_record_of_table2(ye2023):
    """yield.json's claims, from the stage and its record (no files; the slow
    test above checks the written files and their bytes)."""
    from optdesign.pipeline import yield_of
    from optdesign.report.robust_report import yield_record

    study = yield_of(ye2023, "baseline", 3000)
    rec = yield_record(ye2023, study)
    check_table2_record(rec)
    assert int(study.mc.builds.passed.sum()) == round(rec["yield"] * 3000)  # samples.csv's passed column
    assert rec["yield"] == pytest.approx(first_order_yield_of_table2(ye2023), abs=0.05)


def first_order_yield_of_table2(problem):
    """Both wings' strokes above the band's floor, to first order: each wing's
    margin is normal with the first-order sigma of its own part and the
    bearing, and the two are correlated by the bearing's (r0, r3) share of the
    variance (independent parts). Measured: 0.619 against the Monte Carlo's
    0.588 (uniform errors, not normal); one wing alone would be 0.765."""
    from scipy.stats import multivariate_normal

    from optdesign.design.constraints import evaluate
    from optdesign.design.propagation import first_order

    design = Design(**conftest.TABLE2)
    fo = first_order(problem, design)
    z = {r["name"]: r["margin"] for r in evaluate(problem, design)}["stroke_min"] / fo["sigma"]["stroke_min"]
    rho = fo["stroke"]["share"]["r0"] + fo["stroke"]["share"]["r3"]
    return float(multivariate_normal(mean=[0.0, 0.0], cov=[[1.0, rho], [rho, 1.0]]).cdf([z, z]))


@pytest.mark.parametrize("change, message", [
    ({"r0": -0.01}, "tolerances.r0"),
    ({"distribution": "triangular"}, "tolerances.distribution"),
    ({"yield": 1.2}, "tolerances.yield"),
    ({"samples": 10}, "tolerances.samples"),
])
def test_bad_tolerances_are_one_line_exit_2(tmp_path, capsys, change, message):
    f = problem_file(tmp_path, **change)
    assert main(["yield", str(f), "--design", "baseline", "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err and not (tmp_path / "out").exists()


def test_too_few_samples_on_the_command_line_is_exit_2(tmp_path, capsys):
    assert main(["yield", str(problem_file(tmp_path)), "--samples", "5", "-o", str(tmp_path / "o")]) == 2
    assert "--samples" in capsys.readouterr().err


@pytest.mark.parametrize("kept", [None, 500, 0])
def test_the_scatter_counts_the_builds_it_draws(ye2023, kept):
    """--keep-samples N: the scatter draws the N builds samples.csv holds, and
    its legend counts those (it counted every build: 'passes (97)' over an
    empty plot at --keep-samples 0), saying so when it is not all of them."""
    from optdesign.pipeline import yield_of
    from optdesign.report.robust_report import yield_pages

    study = yield_of(ye2023, "baseline", 1000)
    figs = []

    class Pages:
        def savefig(self, fig):
            figs.append(fig)

    yield_pages(Pages(), ye2023, study, kept)
    ax = figs[1].axes[0]
    ok = study.mc.builds.passed[: 1000 if kept is None else kept]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == [f"passes ({int(ok.sum())})", f"fails ({int((~ok).sum())})"]
    drawn = sum(len(line.get_xdata()) for line in ax.get_lines())
    assert drawn == ok.size
    note = [t.get_text() for t in ax.texts]
    assert note == ([] if kept is None else [f"the first {kept} of 1000 builds: the rows of samples.csv (--keep-samples)"])
