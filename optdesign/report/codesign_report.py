"""Outputs of `codesign`: codesign.json, profile.csv/.dxf/.svg (the co-design's
left roller at its crank-0 pose, counter-clockwise, 1440 points: the cam's
conventions and exporters), sequential/profile.csv, codesign.pdf."""

import numpy as np

from ..codesign import CodesignResult, Route
from ..design.yield_ import part_errors
from ..errors import SolveFailed
from .cam_report import certify_part, marks, part_and_pitch, write_profile
from .style import new_figure, pdf_pages, save


def _outline(route: Route, string_diameter: float):
    """(part outline, pitch curve or None) at the left roller's crank-0 pose."""
    pose = float(route.nominal.theta_left[0])
    return part_and_pitch(route.profile, pose, string_diameter)


def record(result: CodesignResult) -> dict:
    c = result.codesign.record()
    tol = result.problem.tolerances
    return {
        "problem": result.problem.name,
        **c,
        "target_yield": tol.target_yield,  # tolerances.yield
        "meets_target": bool(result.codesign.mc.value >= tol.target_yield),  # the Monte Carlo's point estimate
        "fell_back_to_sequential": result.fell_back,
        "two_bodies": result.two_bodies,
        "nlp": {k: v for k, v in result.nlp.items() if k != "time_s"},  # no clocks: two runs, the same bytes
        "judged_by": (f"cam Monte Carlo: {result.codesign.mc.samples} builds, forward simulator at 360 crank angles, "
                      f"parts {tol.parts}, assembly {tol.assembly.phase} within +-{tol.assembly.precision_deg:g} deg, "
                      f"{tol.distribution} errors"),
        "tolerances": tol.model_dump(by_alias=True),
        "sequential": result.sequential.record(),
        "article": result.article.record() if result.article else None,
        **({"article_failed": result.article_failed} if result.article_failed else {}),
        **({"loaded": result.loaded} if result.loaded is not None else {}),
    }


def write_codesign(result: CodesignResult, out) -> dict:
    """Write the co-design's folder into ``out`` (an output.OutputDir)."""
    t = result.problem.string.diameter
    part, pitch = _outline(result.codesign, t)
    cert = certify_part(part, result.problem.manufacturing.min_radius_of_curvature, t)
    if not cert.convex:
        raise SolveFailed(f"{result.problem.name}: the co-design's profile failed its convexity certificate; nothing written")
    write_profile(out, part, pitch, marks=marks(result.codesign.profile, result.codesign.nominal))
    (sx, sy), spitch = _outline(result.sequential, t)
    seq = {"x_mm": sx, "y_mm": sy, **({"pitch_x_mm": spitch[0], "pitch_y_mm": spitch[1]} if spitch else {})}
    out.write_csv("sequential/profile.csv", seq)
    rec = record(result)
    out.write_json("codesign.json", rec)
    with pdf_pages(out.path("codesign.pdf")) as pages:
        _distributions(pages, result)
        _precision(pages, result)
        _scatter(pages, result)
    return rec


def _precision(pages, result):
    """p95 and yield of each route against the assembly precision P (the same builds at every P)."""
    fig, (a1, a2) = new_figure(1, 2)
    for r in _routes(result):
        sw = r.mc.precision_sweep()
        P = [s["precision_deg"] for s in sw]
        a1.plot(P, [s["p95_um"] for s in sw], "o-", label=r.name)
        a2.plot(P, [100 * s["yield"] for s in sw], "o-", label=r.name)
    a1.set_xlabel("assembly precision P, phase within ±P [deg]")
    a1.set_ylabel("p95 peak stuck/slack [µm]")
    a2.set_xlabel("assembly precision P, phase within ±P [deg]")
    a2.set_ylabel("yield [%] (no judged rule reads the phase)")
    a1.legend(fontsize=7)
    fig.suptitle(f"{result.problem.name}: how carefully to assemble (cam Monte Carlo, the same builds at each P)")
    save(pages, fig)


def _routes(result):
    return [r for r in (result.article, result.sequential, result.codesign) if r is not None]


def _distributions(pages, result):
    routes = _routes(result)
    fig, axes = new_figure(1, len(routes), sharey=True)
    axes = np.atleast_1d(axes)
    for ax, r in zip(axes, routes):
        v = r.mc.builds.peak_um[np.isfinite(r.mc.builds.peak_um)]
        s = r.mc.stuck_slack_um(r.nominal_um)
        ax.hist(v, bins=40, color="C0" if r.name != "codesign" else "C2")
        for key, ls in (("p50", "--"), ("p95", "-"), ("p99", ":")):
            ax.axvline(s[key], color="k", ls=ls, lw=1.0, label=f"{key} {s[key]:.1f} µm")
        ax.set_title(f"{r.name}: yield {100 * r.mc.value:.1f} %")
        ax.set_xlabel("peak stuck/slack of a build [µm]")
        ax.legend(fontsize=7)
    axes[0].set_ylabel("builds")
    fig.suptitle(f"{result.problem.name}: built stuck/slack by route (cam Monte Carlo, independent parts)")
    save(pages, fig)


def influential(route: Route, count: int = 2) -> list[str]:
    """The part errors that best separate passing from failing builds (or,
    when all pass, that move the peak most): largest |correlation|."""
    b = route.mc.builds
    errors = part_errors(b.P, b.PR, route.design)
    ok = np.isfinite(b.peak_um)
    target = b.passed.astype(float) if 0 < b.passed.mean() < 1 else b.peak_um
    score = {}
    for n, e in errors.items():
        if np.std(e[ok]) > 0 and np.std(target[ok]) > 0:
            score[n] = abs(float(np.corrcoef(e[ok], target[ok])[0, 1]))
    return sorted(score, key=lambda n: -score[n])[:count]


def _scatter(pages, result):
    r = result.codesign
    names = influential(r)
    if len(names) < 2:
        return
    b = r.mc.builds
    e = part_errors(b.P, b.PR, r.design)
    fig, ax = new_figure()
    for mask, colour, label in ((b.passed, "C2", "pass"), (~b.passed, "C3", "fail")):
        ax.plot(1e3 * e[names[0]][mask], 1e3 * e[names[1]][mask], ".", ms=3, color=colour,
                label=f"{label} ({int(mask.sum())})")
    ax.set_xlabel(f"error of {names[0]} [µm]")
    ax.set_ylabel(f"error of {names[1]} [µm]")
    ax.legend()
    ax.set_title(f"{result.problem.name} co-design: pass/fail by its two most influential part errors")
    save(pages, fig)
