"""Outputs of `optimize`: design.json, report.pdf, region PDFs, kinematics."""

import csv
from contextlib import ExitStack

import numpy as np

from .. import precision
from ..design.choices import choice_records
from ..design.figures import DesignFigures, robust_designs
from ..design.loaded import loaded_record
from ..design.optimize import Outcome
from ..problem.pitch import part_radius
from ..problem.schema import VARIABLES
from .flight_report import flight_page
from .kinematics import plot_flapping, write_kinematics
from .regions import plot_figure5, plot_region
from .robust_report import robust_page, robust_record, tradeoff_columns
from .style import crank_axis, new_figure, pdf_pages, save


def design_record(o: Outcome) -> dict:
    r = o.result
    rec = {
        "problem": o.problem.name,
        "success": r.success,
        "exit_status": r.exit_status,
        "message": r.message,
        "objective": r.objective,
    }
    if o.optimum is not None:
        f = o.optimum.figures()
        rec.update({k: f[k] for k in ("design", "stroke_deg", "stuck_slack_peak_um", "tolerance_mm", "tolerance_binding")})
        rec["constraints"] = f["constraints"]
        rec["sensitivities"] = f["sensitivities"]
        if "loaded" in f:
            rec["loaded"] = f["loaded"]
            rec["loaded_sensitivity"] = f["loaded_sensitivity"]
    else:
        rec["design"] = r.design.as_dict() if r.design is not None else None
        rec["constraints"] = r.constraints
    rec["solver"] = {"iterations": r.iterations, "starts": r.starts,  # no clock: two runs give the same bytes
                     "seed": o.problem.solver.seed, "nlp": "IPOPT via CasADi Opti"}
    rec["baseline"] = o.baseline.figures()
    if o.robust is not None:
        rec["robust"] = robust_record(o.robust)
        if "loaded" in rec["baseline"] and o.robust.search.success:  # stroke.judged: loaded
            rec["robust"]["loaded"] = loaded_record(o.problem, o.robust.search.point.design)
            rec["robust"]["monte_carlo_judges"] = ("each build's sizing rules and closure; the loaded stroke band "
                                                   "is held and judged at the nominal parts (stroke.judged: loaded)")
    if o.problem.string.diameter > 0:  # the radii to make, beside the pitch radii the model ran at
        rec["parts"] = parts_record(o)
    if o.choices is not None:
        rec["choices"] = choice_records(o.choices)
    return rec


def parts_record(o: Outcome) -> dict:
    """design.json's parts: each design's part radii (its pitch radii less t/2)."""
    out = {"string_diameter_mm": o.problem.string.diameter, "note": "design radii above are pitch radii"}
    for label, a in (("optimum", o.optimum), ("baseline", o.baseline)):
        if a is not None:
            out[label] = {n: part_radius(n, v, o.problem) for n, v in a.design.as_dict().items()}
    return out


def _table_page(pages, title, header, rows, col_widths=None, note=""):
    fig, ax = new_figure(figsize=(11.69, 8.27))
    ax.axis("off")
    ax.set_title(title, loc="left", fontsize=12, fontweight="bold")
    t = ax.table(cellText=rows, colLabels=header, loc="upper left", cellLoc="left", colWidths=col_widths)
    t.auto_set_font_size(False)
    t.set_fontsize(8)
    t.scale(1, 1.35)
    if note:
        ax.text(0, 0.02, note, transform=ax.transAxes, fontsize=8, va="bottom", wrap=True)
    save(pages, fig)


def _summary_pages(pages, o: Outcome):
    r, b = o.result, o.baseline
    opt = o.optimum
    bounds = o.problem.bounds
    rows = []
    for n in VARIABLES + ("L",):
        bd = getattr(bounds, n)
        ov = getattr(opt.design, n) if opt else float("nan")
        at = "lower" if opt and abs(ov - bd.lower) < 1e-6 else "upper" if opt and abs(ov - bd.upper) < 1e-6 else ""
        rows.append([n, f"{getattr(b.design, n):.4f}", f"{ov:.4f}", f"{bd.lower:g}", f"{bd.upper:g}", at])
    fig_rows = [
        ["stroke [deg]", f"{np.degrees(b.kinematics.stroke_left):.3f}", f"{np.degrees(opt.kinematics.stroke_left):.3f}" if opt else "-"],
        ["peak stuck/slack [µm]", f"{1e3 * b.kinematics.stuck_slack_peak:.1f}",
         f"{1e3 * opt.kinematics.stuck_slack_peak:.1f}" if opt else "-"],
        ["tolerance t [mm]", f"{b.tolerance.t_mm:.2e}", f"{opt.tolerance.t_mm:.2e}" if opt else "-"],
        ["t limited by", ", ".join(b.tolerance.binding), ", ".join(opt.tolerance.binding) if opt else "-"],
    ]
    status = "SUCCESS" if r.success else "FAILED"
    note = (
        f"{status}: objective {r.objective['name']} = {r.objective['value']} {r.objective['unit']}; "
        f"IPOPT {r.exit_status}, {r.iterations} iterations over {r.starts} starts ({r.message}).\n"
        "t: largest error every dimension may have at once (±t) with no linearised constraint broken. "
        "An optimum on its active constraints has t = 0; objective max_tolerance moves to the centre."
    )
    _table_page(pages, f"{o.problem.name}: design variables", ["variable [mm]", "baseline", "optimum", "lower", "upper", "at bound"],
                rows + [["", "", "", "", "", ""]] + [[a, bb, c, "", "", ""] for a, bb, c in fig_rows], note=note)
    base_rows = {row["name"]: row for row in b.constraints}
    crow = []
    for row in (opt.constraints if opt else r.constraints):
        state = "VIOLATED" if row["violated"] else "active" if row["active"] else ""
        br = base_rows.get(row["name"])
        crow.append([row["name"], row["equation"], row["text"], f"{row['value']:.4g} {row['unit']}",
                     f"{row['bound']:.4g}", f"{row['margin']:.4g}", state,
                     f"{br['margin']:.4g}{' VIOLATED' if br['violated'] else ''}" if br else ""])
    _table_page(pages, f"{o.problem.name}: constraints at the {'optimum' if opt else 'least-violating design'}",
                ["constraint", "eq.", "rule", "value", "bound", "margin", "state", "baseline margin"], crow,
                col_widths=[0.13, 0.07, 0.33, 0.1, 0.08, 0.08, 0.08, 0.13])


def _kinematics_page(pages, o: Outcome):
    fig, (top, bottom) = new_figure(2, 1, sharex=True)
    plot_flapping(top, o.baseline.kinematics, "baseline", alpha=0.6)
    plot_flapping(top, o.optimum.kinematics, "optimum")
    top.set_ylabel("flapping angle β [deg]")
    top.set_title(f"{o.problem.name}: kinematics, optimum against baseline")
    top.legend(fontsize=8, ncol=2)
    top.grid(True, alpha=0.3)
    for label, k, style in (("baseline", o.baseline.kinematics, "--"), ("optimum", o.optimum.kinematics, "-")):
        bottom.plot(np.degrees(k.alpha), 1e3 * k.stuck_slack, style,
                    label=f"{label}: peak {1e3 * k.stuck_slack_peak:.1f} µm")
    bottom.set_ylabel("stuck (+) / slack (−) [µm]")
    bottom.legend(fontsize=8)
    crank_axis(bottom)
    save(pages, fig)


def _sensitivity_page(pages, o: Outcome):
    fig, axes = new_figure(1, 2)
    names = list(VARIABLES)
    x = np.arange(len(names))
    for ax, key, label in ((axes[0], "stroke_deg_per_mm", "∂stroke/∂x [deg/mm]"),
                           (axes[1], "stuck_slack_um_per_mm", "∂(peak stuck/slack)/∂x [µm/mm]")):
        ax.bar(x - 0.2, [o.baseline.sensitivities[n][key] for n in names], 0.4, label="baseline")
        ax.bar(x + 0.2, [o.optimum.sensitivities[n][key] for n in names], 0.4, label="optimum")
        ax.set_xticks(x, names)
        ax.set_ylabel(label)
        ax.axhline(0, color="k", lw=0.6)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].legend()
    fig.suptitle(f"{o.problem.name}: exact sensitivities (CasADi)")
    save(pages, fig)


def failure_record(o: Outcome) -> dict:
    r = o.result
    return {
        "problem": o.problem.name,
        "success": False,
        "exit_status": r.exit_status,
        "message": r.message,
        "violated": [
            {"name": row["name"], "equation": row["equation"], "amount": -row["margin"], "unit": row["unit"],
             **({"point": row["point"]} if "point" in row else {})}
            for row in r.violated()
        ],
        "least_violating_design": r.design.as_dict() if r.design is not None else None,
        "constraints": r.constraints,
        "solver": {"iterations": r.iterations, "starts": r.starts},
        **({"choices": choice_records(o.choices)} if o.choices is not None else {}),
    }


CHOICE_COLUMNS = ("rank", "choice", "status", "objective", "unit", "constraint", "amount", "amount_unit", "active")


def write_choices(out, pages, o: Outcome) -> None:
    """choices.csv and its report page: each discrete choice ranked, with its
    objective, or the constraint that rules it out and by how much."""
    recs = choice_records(o.choices)
    keys = list(dict.fromkeys(k for rec in recs for k in rec))
    header = [*CHOICE_COLUMNS[:2], *(k for k in keys if k not in CHOICE_COLUMNS), *CHOICE_COLUMNS[2:]]
    show = lambda v: "" if v is None else (f"{precision.rounded(v):.10g}" if isinstance(v, float) else str(v))  # noqa: E731
    with open(out.path("choices.csv"), "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(header)
        w.writerows([[show(rec.get(k)) for k in header] for rec in recs])
    short = lambda v: "" if v is None else (f"{v:.4g}" if isinstance(v, float) else str(v))  # noqa: E731
    cols = [k for k in header if k != "active"]
    rows = [[short(rec.get(k))[:48] for k in cols] for rec in recs[:30]]
    wide = {"rank": 0.04, "unit": 0.04, "amount_unit": 0.08, "bore_radius_mm": 0.1, "constraint": 0.26}
    _table_page(pages, f"{o.problem.name}: discrete choices, ranked ({o.problem.objective})", cols, rows,
                col_widths=[wide.get(c, 0.08) for c in cols],
                note=("Each choice is a continuous search over the other variables; the search, the robust search "
                      "and the co-design run on rank 1. Radii are part radii as the file states them. "
                      "Infeasible: the worst broken constraint and by how much; ruled out: before any search. "
                      "A tie (within 1e-9 relative) goes to the smaller bearing (outer diameter, width, bore), "
                      "then the name."))


def write_design_outputs(out, o: Outcome, figures: DesignFigures) -> dict:
    """design.json, report.pdf and its parts: ``figures`` is what the pages draw beyond ``o``
    (design.figures.design_figures(o), which a Study makes once)."""
    rec = design_record(o)
    out.write_json("design.json", rec)
    opt, base = o.optimum, o.baseline
    at, ref, name = opt.design.as_dict(), base.design.as_dict(), o.problem.name
    regions, extra = figures.regions, figures.robust
    with ExitStack() as files:  # each region page is drawn once, into report.pdf and its own file
        pages = files.enter_context(pdf_pages(out.path("report.pdf")))
        alone = {xy: files.enter_context(pdf_pages(out.path(f"region_{xy[0]}_{xy[1]}.pdf"))) for xy in regions}
        figure5 = files.enter_context(pdf_pages(out.path("figure5_replica.pdf")))
        _summary_pages(pages, o)
        if o.choices is not None:
            write_choices(out, pages, o)
        for (x, y), region in regions.items():
            plot_region((pages, alone[(x, y)]), region, at, ref, x, y, name, figures.tied[(x, y)], extra)
        plot_figure5((pages, figure5), figures.figure5, ref, at)
        _kinematics_page(pages, o)
        _sensitivity_page(pages, o)
        if o.robust is not None:
            robust_page(pages, o.problem, o.robust, robust_designs(o), figures.parts)
        if o.flight is not None:
            flight_page(pages, o.problem, o.flight, opt.design)
    if o.robust is not None:
        out.write_csv("tradeoff.csv", tradeoff_columns(o.robust))
    # What `simulate` writes, for the optimum and (in baseline/) the baseline.
    for prefix, a, label in (("", opt, "optimum"), ("baseline/", base, "baseline")):
        write_kinematics(out, a.kinematics, f"{o.problem.name} {label}", prefix)
        out.write_json(f"{prefix}summary.json", {"problem": o.problem.name, "which_design": label,
                                                 **a.kinematics.summary()})
    return rec
