"""Outputs of `yield` (yield.json, samples.csv, yield.pdf) and the robust
parts of `optimize` (design.json's robust block, tradeoff.csv, a report page)."""

import numpy as np

from ..design.figures import PARTS_SAMPLES
from ..design.propagation import judged
from ..design.robust import Robustness
from ..design.yield_ import YieldResult, YieldStudy
from ..model import PARAMS
from ..problem.schema import Problem
from .style import new_figure, pdf_pages, save


def yield_figures(mc: YieldResult) -> dict:
    lo, hi = mc.interval
    name, alone = mc.limiting()
    return {
        "design": mc.design.as_dict(),
        "samples": mc.samples,
        "yield": mc.value,
        "interval_95": [lo, hi],
        "interval_method": "Wilson score",
        "limiting": {"name": name, "yield": alone},
        "constraint_yields": mc.constraint_yields(),
        "percentiles": mc.percentiles(),
    }


def yield_record(problem: Problem, study: YieldStudy) -> dict:
    fo, mcs = study.first_order, study.mc_shares
    b = study.mc.builds
    check = {
        key: {"first_order_sigma": fo[key]["sigma"], "monte_carlo_sigma": mcs[key]["sigma"],
              "first_order_share": fo[key]["share"], "monte_carlo_share": mcs[key]["share"]}
        for key in ("stroke", "stuck_slack_peak")
    }
    if problem.tolerances.assembly.phase == "fixed":  # the first order holds each build at its best phase
        check["stuck_slack_peak"]["first_order_phase"] = "adjusted: not the fixed assembly the Monte Carlo builds"
    margins = {n: {"first_order_sigma": fo["sigma"][n], "monte_carlo_sigma": float(np.nanstd(m))}
               for n, m in b.margins.items()}
    return {
        "problem": problem.name,
        "which_design": study.which,
        "tolerances": problem.tolerances.model_dump(by_alias=True),
        **yield_figures(study.mc),
        "most_influential": study.influential(),
        "variance_shares": check,
        "margin_sigma": margins,
        "judge": "exact closure model per build (grid extremes, parabola vertex, exact value)",
    }


DEFAULT_KEEP_SAMPLES = 100_000  # rows of samples.csv (and points of yield.pdf's scatter) unless told


def write_yield(out, problem: Problem, study: YieldStudy, keep: int | None = None) -> dict:
    """yield.json (every build counted), samples.csv and yield.pdf's scatter
    (the first ``keep`` builds, default DEFAULT_KEEP_SAMPLES: files a laptop opens)."""
    rec = yield_record(problem, study)
    b = study.mc.builds
    rows = min(b.P.shape[1], DEFAULT_KEEP_SAMPLES if keep is None else keep)
    rec["samples_csv_rows"] = rows
    out.write_json("yield.json", rec)
    cols = {n: b.P[i] for i, n in enumerate(PARAMS)}
    if b.PR is not None and b.PR is not b.P:  # independent parts: the right roller's own r1, d, L
        cols.update({f"{n}_right": b.PR[i] for i, n in enumerate(PARAMS) if n in ("r1", "d", "L")})
        cols.update(stroke_right_deg=b.stroke_right_deg)
    cols.update(stroke_deg=b.stroke_deg, stuck_slack_peak_um=b.peak_um, closes=b.closes, passed=b.passed)
    out.write_csv("samples.csv", {k: np.asarray(v)[:rows] for k, v in cols.items()})
    with pdf_pages(out.path("yield.pdf")) as pages:
        yield_pages(pages, problem, study, rows)
    return rec


def _limits(problem: Problem, mc: YieldResult) -> list[float]:
    return [float(c.bound(None)) for c in judged(problem) if c.name in ("stroke_min", "stroke_max")]


def yield_pages(pages, problem: Problem, study: YieldStudy, shown: int | None = None) -> None:
    mc, b = study.mc, study.mc.builds
    lo, hi = mc.interval
    fig, (a1, a2) = new_figure(1, 2)
    ok = b.passed
    for ax, v, label in ((a1, b.stroke_deg, "stroke [deg]"), (a2, b.peak_um, "peak stuck/slack [µm]")):
        fin = np.isfinite(v)
        bins = np.histogram_bin_edges(v[fin], 60) if fin.any() else 10
        ax.hist(v[fin & ok], bins=bins, color="C2", alpha=0.7, label="passes")
        ax.hist(v[fin & ~ok], bins=bins, color="C3", alpha=0.7, label="fails")
        ax.set_xlabel(label)
        ax.set_ylabel("builds")
        ax.grid(True, alpha=0.3)
    for x in _limits(problem, mc):
        a1.axvline(x, color="k", lw=1.4, ls="--")
    a1.text(0.01, 0.98, "dashed: stroke band", transform=a1.transAxes, va="top", fontsize=8)
    a2.axvline(float(np.nanpercentile(b.peak_um, 99)), color="k", lw=1.0, ls=":", label="99th percentile")
    a2.legend(fontsize=8)
    fig.suptitle(f"{problem.name} ({study.which}): Monte Carlo yield {100 * mc.value:.2f} % "
                 f"[{100 * lo:.2f}, {100 * hi:.2f}] of {mc.samples} builds, {problem.tolerances.distribution} "
                 "tolerances", fontsize=10)
    save(pages, fig)

    # the scatter's axes are part dimensions: the line's diameter error (string.tolerance) is no column of b.P
    parts = [n.split("_")[0] for n in study.influential(99)]  # r1_left is r1's row
    x, y = list(dict.fromkeys(n for n in parts if n in PARAMS))[:2]
    i, j = PARAMS.index(x), PARAMS.index(y)
    x0 = mc.design.as_vector()
    fig, ax = new_figure(figsize=(8.27, 6.5))
    first = np.arange(ok.size) < (ok.size if shown is None else shown)  # the builds samples.csv holds
    for mask, colour, label in ((ok, "C2", "passes"), (~ok, "C3", "fails")):  # counts of the dots drawn
        ax.plot(1e3 * (b.P[i, mask & first] - x0[i]), 1e3 * (b.P[j, mask & first] - x0[j]), ".", ms=2,
                color=colour, label=f"{label} ({int((mask & first).sum())})", rasterized=True)  # one image
    if not first.all():
        ax.text(0.01, 0.01, f"the first {int(first.sum())} of {ok.size} builds: the rows of samples.csv "
                "(--keep-samples)", transform=ax.transAxes, fontsize=8)
    share = study.first_order["constraints"].get(mc.limiting()[0], study.first_order["stroke"])["share"]
    ax.set_xlabel(f"error of {x} [µm] (first-order variance share {100 * share[x]:.0f} %)")
    ax.set_ylabel(f"error of {y} [µm] (first-order variance share {100 * share[y]:.0f} %)")
    ax.set_title(f"{problem.name} ({study.which}): the two most influential dimensions of "
                 f"{mc.limiting()[0]}", fontsize=10)
    ax.legend(fontsize=8, markerscale=4)
    ax.grid(True, alpha=0.3)
    save(pages, fig)


def robust_record(rob: Robustness) -> dict:
    s = rob.search
    rec = {"success": s.success, "message": s.message, "target_yield": s.target,
           "rule": "margin - k sigma_g >= 0 for every constraint a built part must meet; "
                   "sigma_g by first-order propagation through exact CasADi derivatives"}
    if s.point is not None:
        p = s.point
        rec.update({"design": p.design.as_dict(), "backoff_k": p.k, "backoff_free": dict(rob.free),
                    "objective": p.objective,
                    "stuck_slack_peak_um": p.peak_um, "yield": yield_figures(p.mc)})
    rec["rounds"] = [{"k": q.k, "yield": q.mc.value, "samples": q.mc.samples} for q in s.history]
    rec["baseline_yield"] = yield_figures(rob.baseline)
    rec["nominal_optimum_yield"] = yield_figures(rob.nominal)
    return rec


def tradeoff_columns(rob: Robustness) -> dict:
    keys = ("k", *PARAMS, "stuck_slack_peak_um", "objective", "yield", "yield_lo", "yield_hi", "samples")
    cols = {"target_yield": [t for t, _ in rob.tradeoff]}
    for key in keys:
        cols[key] = [p.row()[key] if p is not None else np.nan for _, p in rob.tradeoff]
    return cols


def robust_page(pages, problem: Problem, rob: Robustness, designs: list, parts: list) -> None:
    """The trade-off and the robust design's table (``designs``: design.figures.robust_designs),
    then the parts page (``parts``: design.figures.parts_yields of the same designs)."""
    fig, (ax, tab) = new_figure(1, 2, figsize=(11.69, 6.5), width_ratios=[1, 1.15])
    pts = [p for _, p in rob.tradeoff if p is not None]
    if pts:
        yv = np.array([100 * p.mc.value for p in pts])
        err = np.array([[100 * (p.mc.value - p.mc.interval[0]), 100 * (p.mc.interval[1] - p.mc.value)] for p in pts]).T
        ax.errorbar(yv, [p.peak_um for p in pts], xerr=err, fmt="o-", color="C0", capsize=3,
                    label="robust optima (Monte Carlo yield, 95 % interval)")
    for label, mc, peak, m in designs:
        ax.plot(100 * mc.value, peak, m, ms=11, mfc="gold" if m != "s" else "w", mec="k", label=label)
    ax.axvline(100 * rob.search.target, color="0.4", ls="--", lw=1)
    ax.set_xlabel("Monte Carlo yield [%]")
    ax.set_ylabel("peak stuck/slack [µm]")
    ax.set_title(f"{problem.name}: trade-off of peak stuck/slack against yield", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    tab.axis("off")
    rows = []
    for label, mc, peak, _ in designs:
        lo, hi = mc.interval
        d = mc.design
        rows.append([label, f"{d.r0:.3f}", f"{d.r1:.3f}", f"{d.r3:.3f}", f"{d.d:.3f}", f"{peak:.1f}",
                     f"{100 * mc.value:.2f} [{100 * lo:.1f}, {100 * hi:.1f}]", mc.limiting()[0]])
    t = tab.table(cellText=rows, colLabels=["design", "r0", "r1", "r3", "d", "peak [µm]", "yield [%]", "limited by"],
                  loc="upper center", cellLoc="left", colWidths=[0.17, 0.08, 0.08, 0.08, 0.09, 0.1, 0.24, 0.16])
    t.auto_set_font_size(False)
    t.set_fontsize(7)
    t.scale(1, 1.6)
    tol = problem.tolerances
    note = (f"Tolerances ({tol.distribution}): " + ", ".join(f"{n} ±{getattr(tol, n):g}" for n in PARAMS) +
            f" mm. {rob.search.message}. The robust design holds every constraint a built part must meet "
            "with margin ≥ k σ_g (first-order σ from exact derivatives); only the Monte Carlo yield counts." +
            (f" Back-offs that cost next to nothing are held at k = 4: {', '.join(rob.free)}." if rob.free else ""))
    tab.text(0, 0.05, note, transform=tab.transAxes, fontsize=8, wrap=True, va="bottom")
    save(pages, fig)
    parts_page(pages, problem, parts)


def parts_page(pages, problem: Problem, parts: list) -> None:
    """Shared against independent parts (issue 13): each design's Monte Carlo
    yield and p95 peak stuck/slack when left and right parts err together and
    when they err apart (``parts``: design.figures.parts_yields)."""
    rows = []
    for label, by_parts in parts:
        row = [label]
        for kind in ("shared", "independent"):
            mc = by_parts[kind]
            lo, hi = mc.interval
            row += [f"{100 * mc.value:.1f} [{100 * lo:.1f}, {100 * hi:.1f}]",
                    f"{np.nanpercentile(mc.builds.peak_um, 95):.1f}"]
        rows.append(row)
    fig, ax = new_figure(figsize=(11.69, 4.5))
    ax.axis("off")
    t = ax.table(cellText=rows, colLabels=["design", "yield, shared [%]", "p95 peak, shared [µm]",
                                            "yield, independent [%]", "p95 peak, independent [µm]"],
                 loc="upper center", cellLoc="left")
    t.auto_set_font_size(False)
    t.set_fontsize(8)
    t.scale(1, 1.6)
    ax.set_title(f"{problem.name}: parts that err together against parts made apart "
                 f"({PARTS_SAMPLES} builds each; both wings' strokes and every rule on both sides)", fontsize=10)
    ax.text(0, 0.05, "Independent parts: the bearing (r0, r3) is one part; each roller draws its own r1 and d, each "
            "string its own L. The problem's tolerances.parts chooses which model the yields elsewhere use; "
            "the robust co-design (optdesign codesign) is judged under independent parts.",
            transform=ax.transAxes, fontsize=8, wrap=True)
    save(pages, fig)
