"""The report's page of the stroke in flight (stroke.judged: loaded): the
judged loaded stroke against crank frequency for Table 2, the kinematic
optimum and the loaded optimum, with the band, the wingtip limit, each
design's string-wing mode and its sub-harmonics mode / n."""

from ..design.constraints import theta_allow_max_deg
from ..loads.run import HARMONICS
from .style import new_figure, save

COLOURS = ("0.45", "tab:blue", "tab:green")


def flight_page(pages, problem, flight: dict, optimum) -> None:
    fig, ax = new_figure()
    st, wing = problem.stroke, problem.wing
    lo, hi = st.target_deg - (st.tolerance_deg or 0.0), st.target_deg + (st.tolerance_deg or 0.0)
    ax.axhspan(lo, hi, color="#7fc97f", alpha=0.4, label=f"band {lo:g}-{hi:g} deg")
    if wing.clearance_reading != "none":
        limit = wing.redundancy * float(theta_allow_max_deg(problem, optimum.d, optimum.r1))
        ax.axhline(limit, color="tab:red", ls="--", label=f"wingtip limit {limit:.1f} deg (loaded optimum)")
    f_lo, f_hi = None, None
    for colour, (label, s) in zip(COLOURS, flight.items()):
        f = s["frequency_hz"]
        f_lo, f_hi = f[0], f[-1]
        ax.plot(f, s["stroke_loaded_deg"], "o-", ms=3, color=colour,
                label=f"{label} (kinematic {s['stroke_kinematic_deg']:.1f} deg, mode {s['mode_hz']:.3g} Hz)")
        bad = [i for i, ok in enumerate(s["judged_ok"]) if not ok]
        ax.plot([f[i] for i in bad], [s["stroke_loaded_deg"][i] for i in bad], "x", color="tab:red", ms=9)
        for n in range(1, 2 * HARMONICS + 1):  # the mode and mode / n in view: crank harmonic n meets it
            if f_lo <= s["mode_hz"] / n <= f_hi:
                ax.axvline(s["mode_hz"] / n, color=colour, ls=":", alpha=0.7)
    ax.set_xlabel("crank frequency [Hz]")
    ax.set_ylabel("loaded stroke [deg] (loads stage, judged by solve_ivp)")
    ax.set_title(f"{problem.name}: the stroke in flight (dotted: mode / n; x: judge beyond its limits)",
                 loc="left", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=7)
    save(pages, fig)
