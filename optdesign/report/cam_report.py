"""Outputs of `cam`: profile.csv, profile.dxf, profile.svg, cam.pdf, summary.json."""

import ezdxf
import numpy as np

from ..cam.run import CamOutcome
from ..cam.smoothing import certify
from ..errors import SolveFailed
from ..geometry.support import FourierSupport
from .style import crank_axis, new_figure, pdf_pages, save

OUTLINE_POINTS = 1440


def outline(profile: FourierSupport, pose: float, n: int = OUTLINE_POINTS):
    """Closed CCW outline (first point not repeated), turned to ``pose``."""
    phi = np.linspace(0, 2 * np.pi, n, endpoint=False)
    x, y = profile.point(phi)
    c, s = np.cos(pose), np.sin(pose)
    return c * x - s * y, s * x + c * y


def write_dxf(path, x, y) -> None:
    """One closed LWPOLYLINE, R2000, mm. Dates, GUIDs and ezdxf's marker are
    its fixed ones, so the same outline always gives the same bytes."""
    before = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True
    try:
        doc = ezdxf.new("R2000", setup=False)
        doc.units = ezdxf.units.MM
        doc.header["$MEASUREMENT"] = 1  # metric
        doc.modelspace().add_lwpolyline(list(zip(map(float, x), map(float, y))), close=True)
        doc.saveas(path)
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = before


SVG_MARGIN = 0.5  # mm round the outline


def write_svg(path, x, y) -> None:
    """One closed path, 1 user unit = 1 mm (width and height in mm, viewBox in
    mm), y turned to point down as SVG's does; fixed number format."""
    x, sy = np.asarray(x, float), -np.asarray(y, float)
    x0, y0 = x.min() - SVG_MARGIN, sy.min() - SVG_MARGIN
    w, h = np.ptp(x) + 2 * SVG_MARGIN, np.ptp(sy) + 2 * SVG_MARGIN
    pts = " L ".join(f"{a:.6f} {b:.6f}" for a, b in zip(x, sy))
    with open(path, "w", encoding="utf-8", newline="\n") as fh:
        fh.write('<?xml version="1.0" encoding="UTF-8"?>\n'
                 f'<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{w:.6f}mm" height="{h:.6f}mm" '
                 f'viewBox="{x0:.6f} {y0:.6f} {w:.6f} {h:.6f}">\n'
                 f'  <path d="M {pts} Z" fill="none" stroke="black" stroke-width="0.02"/>\n</svg>\n')


def summary(o: CamOutcome, method: str, which: str, cert) -> dict:
    sol, deg = o.solution, np.degrees
    k = o.kinematics(method)
    phi = np.linspace(0, 2 * np.pi, 20000, endpoint=False)
    retreat = sol.retreat_nodes
    alpha_nodes = 2 * np.pi * np.array(retreat) / sol.theta.size
    at = np.interp(alpha_nodes, o.transcription.alpha, np.abs(o.transcription.stuck_slack)) if retreat else []
    return {
        "design": o.design.as_dict(),
        "which_design": which,
        "method": method,
        "point_bearing": o.spec.point_bearing,
        "stroke_deg": {"circle": float(deg(o.circle.stroke_left)), "cam": float(deg(k.stroke_left)),
                       "march": float(deg(o.march.stroke_left)), "transcription": float(deg(o.transcription.stroke_left))},
        "stuck_slack_peak_um": {"circle": 1e3 * o.circle.stuck_slack_peak, "march": 1e3 * o.march.stuck_slack_peak,
                                "transcription": 1e3 * o.transcription.stuck_slack_peak},
        "peak_ratio_to_circle": k.stuck_slack_peak / o.circle.stuck_slack_peak,
        "string_length_mm": {"circle": o.circle.L, "march": o.march.L, "transcription": o.transcription.L},
        "min_radius_of_curvature_mm": float(np.min(o.profile(method).radius_of_curvature(phi))),
        "certificate": cert.as_dict(),
        "nodes": o.spec.nodes,
        "harmonics": o.spec.harmonics,
        "envelope_mm": [o.spec.min_radius, o.spec.max_radius],
        "solver": {"success": sol.success, "exit_status": sol.exit_status, "iterations": sol.iterations,
                   "peak_at_nodes_um": sol.peak_nlp_um},  # no clock: two runs give the same bytes
        "retreat": {"nodes": len(retreat), "crank_deg": [float(a) for a in deg(alpha_nodes)],
                    "stuck_slack_there_um": float(1e3 * np.max(at)) if retreat else 0.0},
        "march_steps_missing_the_ellipse": o.march_misses,
        "march": march_verdict(o),
        "waveform": o.tracking.as_dict() if o.tracking is not None else None,
        "judged_by": "forward simulator, 3600 crank angles; best phase offset and string length",
        "support_function": {"a": list(map(float, o.profile(method).a)), "b": list(map(float, o.profile(method).b))},
        **({"loaded": o.loaded} if o.loaded is not None else {}),
    }


def exported_certificate(o: CamOutcome, method: str):
    """The outline as exported (at its pose at crank angle 0) and its certificate."""
    x, y = outline(o.profile(method), float(o.kinematics(method).theta_left[0]))
    return x, y, certify(x, y, o.spec.min_radius_of_curvature * (1 - 1e-3))


def march_verdict(o: CamOutcome) -> dict:
    """Can the article's march be exported, and if not, why; what it does to the stroke."""
    cert = exported_certificate(o, "march")[2]
    why = o.march_failure or (None if cert.convex and cert.meets_min_radius else
                              f"its outline fails the certificate ({cert.as_dict()})")
    deg = np.degrees
    return {"exportable": why is None, "why_not": why, "certificate": cert.as_dict(),
            "stroke_change_deg": float(deg(o.march.stroke_left - o.circle.stroke_left)),
            "holds_the_stroke": bool(abs(o.march.stroke_left - o.circle.stroke_left) <= o.spec.stroke_tolerance),
            "steps_missing_the_ellipse": o.march_misses}


def write_cam(out, o: CamOutcome, method: str, which: str, title: str) -> dict:
    x, y, cert = exported_certificate(o, method)
    if method == "march" and o.march_failure:
        raise SolveFailed(f"{title}: {o.march_failure}; nothing written")
    if not cert.convex:
        raise SolveFailed(f"{title}: the {method} profile failed its convexity certificate; nothing written")
    out.write_csv("profile.csv", {"x_mm": x, "y_mm": y}, fmt="%.9f")
    write_dxf(out.path("profile.dxf"), x, y)
    write_svg(out.path("profile.svg"), x, y)
    rec = summary(o, method, which, cert)
    out.write_json("summary.json", rec)
    with pdf_pages(out.path("cam.pdf")) as pages:
        _polar_page(pages, o, method, title)
        _stuck_page(pages, o, title)
        _curvature_page(pages, o, method, title)
        _waveform_page(pages, o, method, title)
    return rec


def _march_label(o):
    return "march (article): no profile, circle shown" if o.march_failure else "march (article)"


def _polar_page(pages, o, method, title):
    fig, ax = new_figure(subplot_kw={"projection": "polar"}, figsize=(7.5, 7.5))
    phi = np.linspace(0, 2 * np.pi, 1441)
    for name, prof, style in (("circle", FourierSupport.circle(o.design.r1), "k--"),
                              (_march_label(o), o.march_profile, "C1-"),
                              ("transcription", o.solution.profile, "C0-")):
        x, y = prof.point(phi)
        ax.plot(np.arctan2(y, x), np.hypot(x, y), style, lw=1.4 if name == "transcription" else 1, label=name)
    c = o.transcription.contact_left
    ax.fill_between(np.linspace(c.min(), c.max(), 50), 0, o.spec.max_radius, color="C0", alpha=0.08,
                    label="contact range (transcription)")
    ax.set_title(f"{title}: roller profile, polar [mm], roller frame (E at 0°); exported: {method}", fontsize=9)
    ax.legend(loc="lower left", fontsize=8, bbox_to_anchor=(-0.1, -0.1))
    save(pages, fig)


def _stuck_page(pages, o, title):
    fig, ax = new_figure()
    for name, k, style in (("circle", o.circle, "k--"), (_march_label(o), o.march, "C1-"),
                           ("transcription", o.transcription, "C0-")):
        ax.plot(np.degrees(k.alpha), 1e3 * k.stuck_slack, style,
                label=f"{name}: peak {1e3 * k.stuck_slack_peak:.1f} µm, stroke {np.degrees(k.stroke_left):.2f}°")
    ax.axhline(0, color="0.5", lw=0.6)
    ax.set_ylabel("stuck (+) / slack (−) [µm]")
    bearing = "point bearing" if o.spec.point_bearing else f"bearing r3 = {o.design.r3:g} mm"
    v = march_verdict(o)
    note = ("march exportable" if v["exportable"] else f"march NOT exportable: {v['why_not']}") + (
        f"; it changes the stroke by {v['stroke_change_deg']:+.2f}°, {v['steps_missing_the_ellipse']} steps miss Eq. 25's ellipse")
    ax.set_title(f"{title}: stuck/slack by the forward simulator ({bearing})\n{note}", fontsize=9)
    ax.legend(fontsize=8)
    crank_axis(ax)
    save(pages, fig)


def _curvature_page(pages, o, method, title):
    fig, ax = new_figure()
    phi = np.linspace(0, 2 * np.pi, 2000)
    ax.plot(np.degrees(phi), o.profile(method).radius_of_curvature(phi), label=f"{method} profile")
    ax.axhline(o.spec.min_radius_of_curvature, color="C3", ls="--", label="minimum (manufacturing)")
    ax.axhline(o.design.r1, color="k", ls=":", label="circle r1")
    ax.set_xlabel("normal angle along the profile, roller frame [deg]")
    ax.set_ylabel("radius of curvature [mm]")
    ax.set_xlim(0, 360)
    ax.set_xticks(np.arange(0, 361, 60))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"{title}: radius of curvature")
    save(pages, fig)


def _waveform_page(pages, o, method, title):
    fig, axes = new_figure(2 if o.tracking else 1, 1, sharex=True, figsize=(8.27, 7.5 if o.tracking else 5.8))
    ax = axes[0] if o.tracking else axes
    for name, k, style in (("circle", o.circle, "k--"), (method, o.kinematics(method), "C0-")):
        ax.plot(np.degrees(k.alpha), np.degrees(k.flap_left), style, label=f"{name}, left roller")
    ax.set_ylabel("flapping angle β_L [deg]")
    ax.set_title(f"{title}: flapping waveform")
    t = o.tracking
    if t is not None:
        a = np.degrees(t.alpha)
        ax.plot(a, np.degrees(t.achieved + t.offset), "C2-", lw=1, label="transcription at the design's L (judged)")
        ax.plot(a, np.degrees(t.target + t.offset), "C3:", lw=1.6, label="prescribed target")
        err = axes[1]
        err.plot(a, np.degrees(t.achieved - t.target), "C3-", label="re-simulated − target")
        for s in (-1, 1):
            err.axhline(s * t.tolerance_deg, color="0.4", ls="--", lw=0.8)
        verdict = "met" if t.met else "NOT met"
        err.set_title(f"tracking error (forward simulator): peak {t.peak_deg:.3g}°, RMS {t.rms_deg:.3g}°; "
                      f"tolerance ±{t.tolerance_deg:g}°: {verdict}", fontsize=9)
        err.set_ylabel("error [deg]")
        crank_axis(err)
    ax.legend(fontsize=8)
    crank_axis(ax)
    save(pages, fig)
