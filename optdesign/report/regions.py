"""Feasible-region plots: slices of the design space through the optimum."""

import numpy as np
from matplotlib.patches import Patch

from ..design.constraints import Quantities, constraints_for, margins_on, stroke_deg
from ..design.propagation import first_order
from ..model.batch import stroke_and_peak
from ..problem.schema import VARIABLES, Problem
from .style import new_figure, save

LABEL = {"r0": "r0 [mm]", "r1": "r1 [mm]", "r3": "r3 [mm]", "d": "d [mm]"}


def ties_d_to_span(problem: Problem, centre: dict, xname: str, yname: str) -> bool:
    """Where the span limit binds at ``centre`` and d is not on an axis, d
    follows it (d = D_span/2 - r1), as in the article's Figure 5; a plain
    slice would shrink the region to the line r1 = const."""
    at_limit = abs(2 * (centre["d"] + centre["r1"]) - problem.envelope.D_span) < 1e-6
    return at_limit and "d" not in (xname, yname) and "r1" in (xname, yname)


FIXED_SPAN = 0.5  # mm either side of a fixed variable's value on a region plot


def slice_margins(problem: Problem, objective: str, centre: dict, xname: str, yname: str, n: int = 81):
    """Grid over the bounds of (x, y), the other variables at ``centre``
    (d tied to the span limit where ties_d_to_span says so).

    Returns X, Y, stroke_deg, {constraint: margin}, peak stuck/slack [um];
    NaN where no loop closes."""
    b = problem.bounds

    def axis(name):  # a fixed variable (equal bounds): the region round its value, +-FIXED_SPAN
        lo, hi = getattr(b, name).lower, getattr(b, name).upper
        return np.linspace(max(lo - FIXED_SPAN, 0.0), hi + FIXED_SPAN, n) if lo == hi else np.linspace(lo, hi, n)

    X, Y = np.meshgrid(axis(xname), axis(yname))
    v = {k: np.full(X.shape, float(centre[k])) for k in VARIABLES}
    v[xname], v[yname] = X, Y
    if ties_d_to_span(problem, centre, xname, yname):
        v["d"] = problem.envelope.D_span / 2 - v["r1"]
    closes = (v["r0"] + v["r3"] + v["r1"] < v["d"]) & (v["r0"] > 0) & (v["r1"] > 0)
    stroke, peak = np.full(X.shape, np.nan), np.full(X.shape, np.nan)
    P = np.array([v["r0"][closes], v["r1"][closes], v["r3"][closes], v["d"][closes]])
    if P.size:
        L = 2 * P[3] + 20.0  # L only shifts the angle; long enough to reach
        exact, peak_mm = stroke_and_peak(np.vstack([P, L]), 120)
        peak[closes] = 1e3 * peak_mm
        stroke[closes] = stroke_deg(problem, P[0], P[1], lambda: np.degrees(exact))
    q = Quantities(v["r0"], v["r1"], v["r3"], v["d"], problem.design.L, stroke)
    return X, Y, stroke, margins_on(constraints_for(problem, objective), q, closes), peak


def backed_off(problem: Problem, point) -> dict:
    """What the region plots draw of a robust design (design.robust.Point):
    its dimensions, and each backed-off boundary margin = k sigma_g, with
    sigma_g from first-order propagation at the robust design."""
    sigma = first_order(problem, point.design)["sigma"]
    return {"design": point.design.as_dict(), "k": point.k, "offset": {n: point.k * s for n, s in sigma.items()}}


def _band_outline(ax, X, Y, stroke, margins, ok_sizing):
    """Fill and outline the designs that meet every constraint, drawn between
    the stroke limits' iso-lines where sizing holds: contour interpolation
    keeps a band thinner than a grid cell visible, and the thick outline has
    a width of its own."""
    rows = [n for n in ("stroke_min", "stroke_max") if n in margins]
    if not rows:
        return
    # margin = stroke - lo (stroke_min) and hi - stroke (stroke_max)
    lo = float(np.nanmedian(stroke - margins["stroke_min"]))
    hi = float(np.nanmedian(stroke + margins["stroke_max"])) if "stroke_max" in margins else float(np.nanmax(stroke))
    s = np.where(ok_sizing, stroke, np.nan)
    if not (np.nanmin(s) < hi and np.nanmax(s) > lo):
        return
    ax.contourf(X, Y, s, levels=[lo, hi], colors=["#7fc97f"])
    ax.contour(X, Y, s, levels=[lo, hi] if "stroke_max" in margins else [lo], colors=["#1b7837"], linewidths=2.6)


def plot_region(pages, region, optimum: dict, baseline: dict, xname, yname, title, tied=False, robust=None):
    """``region`` is what slice_margins returned for (xname, yname);
    ``robust``: what backed_off returned, or None."""
    X, Y, stroke, margins, peak = region
    fig, ax = new_figure(figsize=(8.27, 6.5))
    with np.errstate(invalid="ignore"):
        ok_all = np.all([m >= 0 for m in margins.values()], axis=0)
        ok_sizing = np.all([m >= 0 for n, m in margins.items() if not n.startswith("stroke")], axis=0)
    ax.contourf(X, Y, ok_sizing.astype(float), levels=[0.5, 1.5], colors=["#dbe9f6"])
    ax.contourf(X, Y, ok_all.astype(float), levels=[0.5, 1.5], colors=["#7fc97f"])
    _band_outline(ax, X, Y, stroke, margins, ok_sizing)
    ax.contourf(X, Y, np.isnan(stroke).astype(float), levels=[0.5, 1.5], colors="none", hatches=["//"])
    for i, (name, m) in enumerate(margins.items()):
        if np.nanmin(m) < 0 < np.nanmax(m):
            cs = ax.contour(X, Y, m, levels=[0.0], colors=[f"C{i % 10}"], linewidths=1.4)
            ax.clabel(cs, fmt={0.0: name}, fontsize=7, inline=True)
            if robust is not None and name in robust["offset"]:
                ax.contour(X, Y, m, levels=[robust["offset"][name]], colors=[f"C{i % 10}"], linewidths=1.0,
                           linestyles="dashed")
    if np.any(np.isfinite(peak)):
        obj = ax.contour(X, Y, peak, levels=_peak_levels(peak), colors="0.15", linewidths=0.5, alpha=0.7)
        ax.clabel(obj, fmt="%.0f µm", fontsize=6)
    if np.any(np.isfinite(stroke)):
        levels = np.arange(20, 360, 20)
        iso = ax.contour(X, Y, stroke, levels=levels, colors="0.35", linewidths=0.6, linestyles="dotted")
        ax.clabel(iso, fmt="%.0f°", fontsize=7)
    ax.plot(optimum[xname], optimum[yname], "*", ms=16, mfc="gold", mec="k", label="optimum")
    ax.plot(baseline[xname], baseline[yname], "s", ms=9, mfc="w", mec="k", label="baseline (projected)")
    if robust is not None:
        r = robust["design"]
        ax.plot(r[xname], r[yname], "D", ms=9, mfc="tab:orange", mec="k",
                label=f"robust design (projected), k = {robust['k']:.2f}")
    fixed = ", ".join(
        "d = D_span/2 − r1" if tied and k == "d" else f"{k} = {optimum[k]:.3f} mm"
        for k in VARIABLES if k not in (xname, yname)
    )
    ax.set_title(f"{title}: feasible region in ({xname}, {yname}), slice at {fixed}", fontsize=10)
    ax.set_xlabel(LABEL[xname])
    ax.set_ylabel(LABEL[yname])
    handles, _ = ax.get_legend_handles_labels()
    handles += [
        Patch(color="#7fc97f", label="all constraints met"),
        Patch(color="#dbe9f6", label="sizing met, stroke requirement not"),
        Patch(facecolor="w", hatch="//", label="no loop closes"),
    ]
    ax.legend(handles=handles, loc="upper right", fontsize=8, framealpha=0.9)
    key = "dotted: stroke iso-lines [deg]; thin grey: peak stuck/slack [µm]; thick green: outline of all met"
    if robust is not None:
        key += "; dashed: robust back-off margin = k σ_g"
    ax.text(0.01, 0.01, key, transform=ax.transAxes, fontsize=7, color="0.35")
    save(pages, fig)


def _peak_levels(peak) -> np.ndarray:
    """About ten round levels of peak stuck/slack over the plot [um]."""
    lo, hi = np.nanpercentile(peak, [2, 98])
    step = 10 ** np.floor(np.log10(max(hi - lo, 1e-9) / 8))
    step *= 5 if (hi - lo) / step > 40 else 2 if (hi - lo) / step > 16 else 1
    return np.arange(np.ceil(lo / step) * step, hi, step)


def plot_figure5(pages, problem: Problem, baseline: dict, optimum: dict | None = None, n: int = 301):
    """The article's Figure 5: the (r1, r3) region of its simplified system,
    Eq. 11 (stroke fixed through Eq. 14, d from the span) with Eq. 12."""
    env, man = problem.envelope, problem.manufacturing
    target = problem.stroke.target_deg if problem.stroke else 160.0
    kr = (target - 0.3) / 112.5
    r1, r3 = np.meshgrid(np.linspace(0.5, 3.0, n), np.linspace(0.5, 3.0, n))
    d = env.D_span / 2 - r1
    rules = {
        f"2({kr:.3f} r1 + r3) ≤ D_width": env.D_width - 2 * (kr * r1 + r3),
        "2 r1 ≤ D_width": env.D_width - 2 * r1,
        f"{1 + kr:.3f} r1 + r3 < {problem.collision_margin:g} d": problem.collision_margin * d - ((1 + kr) * r1 + r3),
        f"r1 ≥ {man.r1_min:g}": r1 - man.r1_min,
        f"r3 ≥ {man.r3_min:g}": r3 - man.r3_min,
    }
    ok = np.all([m >= 0 for m in rules.values()], axis=0)
    fig, ax = new_figure(figsize=(8.27, 6.5))
    ax.contourf(r1, r3, ok.astype(float), levels=[0.5, 1.5], colors=["#7fc97f"])
    for i, (name, m) in enumerate(rules.items()):
        if m.min() < 0 < m.max():
            cs = ax.contour(r1, r3, m, levels=[0.0], colors=[f"C{i}"], linewidths=1.4)
            ax.clabel(cs, fmt={0.0: name}, fontsize=7)
    ax.plot(baseline["r1"], baseline["r3"], "s", ms=9, mfc="w", mec="k", label="baseline")
    if optimum is not None:
        ax.plot(optimum["r1"], optimum["r3"], "*", ms=16, mfc="gold", mec="k", label="optimum (exact model)")
    ax.set_xlabel("r1 [mm]")
    ax.set_ylabel("r3 [mm]")
    ax.set_title(
        f"Figure 5 replica: simplified system (Eqs. 11-12), r0 = {kr:.3f} r1 for {target:g}°, "
        f"d = D_span/2 − r1", fontsize=10,
    )
    ax.legend(loc="upper right")
    ax.grid(True, alpha=0.3)
    save(pages, fig)
