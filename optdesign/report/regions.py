"""Feasible-region plots: slices of the design space through the optimum
(the grids: design.figures, made by the study; drawn here)."""

import numpy as np
from matplotlib.patches import Patch

from ..problem.schema import VARIABLES
from .style import new_figure, save

LABEL = {"r0": "r0 [mm]", "r1": "r1 [mm]", "r3": "r3 [mm]", "d": "d [mm]"}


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


def plot_figure5(pages, figure5, baseline: dict, optimum: dict | None = None):
    """The article's Figure 5 (``figure5``: design.figures.figure5_region's grid)."""
    r1, r3, rules, ok, kr, target = figure5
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
