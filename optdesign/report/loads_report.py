"""The loads stage's files: loads.csv, summary.json, loads.pdf; and a
frequency sweep's sweep.csv and sweep.pdf. Every figure is the judge's."""

import numpy as np

from ..loads.run import HARMONICS, resonance_warning
from .style import crank_axis, new_figure, pdf_pages, save


def loads_columns(r) -> dict:
    j = r.judged
    omega = 1.0 / j.series("dt_dalpha")
    tau = j.series("tau_crank")
    return {
        "alpha_deg": np.degrees(j.alpha),
        "time_s": j.time,
        "beta_deg": np.degrees(j.x[0]),
        "tension_left_N": j.series("T_left"),
        "tension_right_N": j.series("T_right"),
        "crank_torque_Nmm": tau,
        "current_mA": 1e3 * j.series("current"),
        "power_mW": tau * omega,
        "bearing_load_N": j.series("bearing_load"),
        "axle_load_left_N": j.series("axle_load_left"),
        "axle_load_right_N": j.series("axle_load_right"),
    }


def write_loads(out, r) -> str:
    cols = loads_columns(r)
    s = r.summary()
    out.write_csv("loads.csv", cols)
    out.write_json("summary.json", {"problem": r.problem.name, **s})
    a = cols["alpha_deg"]
    with pdf_pages(out.path("loads.pdf")) as pages:
        fig, (top, mid, bottom) = new_figure(3, 1, sharex=True)
        top.plot(a, cols["tension_left_N"], label="left loop")
        top.plot(a, cols["tension_right_N"], "--", label="right loop")
        top.set_ylabel("tension [N]")
        top.set_title(f"{r.title}: {s['frequency_hz']:.2f} Hz, peak {s['tension_peak_N']:.3g} N")
        top.legend(loc="upper right")
        mid.plot(a, cols["crank_torque_Nmm"])
        mid.set_ylabel("crank torque [N mm]")
        bottom.plot(a, cols["current_mA"])
        bottom.set_ylabel("motor current [mA]")
        for ax in (top, mid, bottom):
            crank_axis(ax)
        save(pages, fig)
        fig, ax = new_figure()
        ax.plot(a, np.degrees(r.kinematic_beta()), "--", label=f"kinematic ({s['stroke_kinematic_deg']:.1f}°)")
        ax.plot(a, cols["beta_deg"], label=f"loaded ({s['stroke_loaded_deg']:.1f}°)")
        ax.set_ylabel("flapping angle β [deg]")
        ax.set_title(f"{r.title}: loaded against kinematic flapping angle")
        ax.legend(loc="upper right")
        crank_axis(ax)
        save(pages, fig)
        current_waveform(pages, r, cols, s)
    warning = resonance_warning(s)
    return (f"{r.title}: {s['frequency_hz']:.2f} Hz, peak tension {s['tension_peak_N']:.3g} N, "
            f"RMS crank torque {s['crank_torque_rms_Nmm']:.3g} N mm, RMS current {s['current_rms_mA']:.1f} mA, "
            f"stroke {s['stroke_kinematic_deg']:.1f} -> {s['stroke_loaded_deg']:.1f} deg "
            f"(judge: {s['judge']['beta_max_diff_deg']:.2g} deg, {100 * s['judge']['tension_max_diff_of_peak']:.2g} % of peak)"
            f" -> {out.target}" + (f"\n{warning}" if warning else ""))


def current_waveform(pages, r, cols, s):
    """The motor current against time over two crank turns, as the article's
    Figure 23 shows it, with its RMS (Eq. 27)."""
    t, i = cols["time_s"], cols["current_mA"]
    period = 1.0 / s["frequency_hz"]
    fig, ax = new_figure()
    ax.plot(np.concatenate([t, t + period]), np.concatenate([i, i]), lw=1.2)
    ax.axhline(s["current_rms_mA"], color="0.4", ls="--", label=f"RMS {s['current_rms_mA']:.1f} mA")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("motor current [mA]")
    supply = "regenerative supply" if s["parameters"]["motor"]["regenerative"] else "supply sinks no current"
    ax.set_title(f"{r.title}: motor current ({supply}; cf. the article's Fig. 23)")
    ax.legend(loc="upper right")
    ax.grid(True, alpha=0.3)
    save(pages, fig)


SWEEP_COLUMNS = ("frequency_hz", "stroke_loaded_deg", "stroke_kinematic_deg", "tension_peak_N", "tension_rms_N",
                 "crank_torque_rms_Nmm", "current_rms_mA", "power_mean_mW", "slack_fraction")


def mode_marks(mode: float, frequencies) -> list[int]:
    """The n whose mode/n lies within the swept frequencies, in either order (30:12:3 lost them)."""
    return [n for n in range(1, HARMONICS + 1) if min(frequencies) <= mode / n <= max(frequencies)]


def write_loads_sweep(out, results) -> str:
    rows = [r.summary() for r in results]
    cols = {c: [row[c] for row in rows] for c in SWEEP_COLUMNS}
    cols["judge_beta_diff_deg"] = [row["judge"]["beta_max_diff_deg"] for row in rows]
    cols["judge_tension_diff_of_peak"] = [row["judge"]["tension_max_diff_of_peak"] for row in rows]
    cols["mode_frequency_hz"] = [row["mode_frequency_hz"] for row in rows]
    cols["near_resonance"] = [int(row["near_resonance"]) for row in rows]
    cols["judged_ok"] = [int(r.judged_ok) for r in results]  # the judge within its limits (else exit 3)
    cols["nodes"] = [row["nlp"]["nodes"] for row in rows]  # collocation nodes (more where the judge needed them)
    out.write_csv("sweep.csv", cols)
    f = cols["frequency_hz"]
    with pdf_pages(out.path("sweep.pdf")) as pages:
        fig, axes = new_figure(3, 1, sharex=True)
        for ax, key, label in zip(axes, ("stroke_loaded_deg", "tension_peak_N", "current_rms_mA"),
                                  ("loaded stroke [deg]", "peak tension [N]", "RMS current [mA]")):
            ax.plot(f, cols[key], "o-")
            bad = [i for i, ok in enumerate(cols["judged_ok"]) if not ok]
            if bad:  # points whose judge disagrees beyond its limits
                ax.plot([f[i] for i in bad], [cols[key][i] for i in bad], "x", color="tab:red", ms=10, mew=2,
                        label="judge beyond its limits" if ax is axes[0] else None)
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
        mode = rows[0]["mode_frequency_hz"]
        marks = mode_marks(mode, f)
        for ax in axes:  # the string-wing mode and its sub-harmonics mode/n (crank harmonic n meets it)
            for n in marks:
                ax.axvline(mode / n, color="tab:red", ls="-" if n == 1 else ":", alpha=0.6,
                           label=f"mode {mode:.3g} Hz and mode/n" if ax is axes[0] and n == marks[0] else None)
        axes[0].axhline(rows[0]["stroke_kinematic_deg"], color="0.5", ls="--", label="kinematic")
        axes[0].legend(loc="best")
        axes[0].set_title(f"{results[0].title}: frequency sweep")
        axes[-1].set_xlabel("crank frequency [Hz]")
        save(pages, fig)
    near = [row["frequency_hz"] for row in rows if row["near_resonance"]]
    warning = (f"\nwarning: {len(near)} of {len(rows)} frequencies ({', '.join(f'{x:.3g}' for x in near[:6])} Hz"
               f"{', ...' if len(near) > 6 else ''}) put a crank harmonic within 15 % of the string-wing mode "
               f"{rows[0]['mode_frequency_hz']:.3g} Hz") if near else ""
    return f"{results[0].title}: {len(rows)} frequencies {f[0]:g}-{f[-1]:g} Hz -> {out.target}{warning}"
