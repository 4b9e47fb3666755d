"""Outputs of `cam`: profile.csv, profile.dxf, profile.svg, cam.pdf, summary.json."""

import ezdxf
import numpy as np

from .. import precision
from ..cam.run import CamOutcome, least_axis_distance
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


# The NLPs hold the axle's clearance at their sampled normal angles; between
# them a 6-harmonic profile dips by about h'' dphi^2 / 8, a few nm at 720 angles.
AXLE_SLACK = 1e-5  # mm


def marks(profile: FourierSupport, k) -> dict:
    """Where to fix the string and the spar on an outline at its crank-0 pose
    (``k``: the cam's CamKinematics): the anchor E (normal angle 0, the
    outline's first point, so profile.csv's first row) and the spar's line from
    the axis, at the angle it has at crank 0 (pi at mid-stroke, turning with
    the roller), three mean radii long."""
    pose = float(k.theta_left[0])
    ex, ey = profile.point(0.0)
    c, s = np.cos(pose), np.sin(pose)
    spar = np.pi - float(k.flap_left[0])
    r = 3.0 * float(profile.a[0])
    return {"ANCHOR": (float(c * ex - s * ey), float(s * ex + c * ey)),
            "SPAR": ((0.0, 0.0), (r * np.cos(spar), r * np.sin(spar)))}


def part_and_pitch(profile: FourierSupport, pose: float, string_diameter: float):
    """(x, y) of the part outline to machine, the pitch curve (the string's
    centre line) offset inward by t/2, and (x, y) of the pitch curve (None at t = 0)."""
    part = outline(profile.offset(-0.5 * string_diameter), pose)
    return part, (outline(profile, pose) if string_diameter > 0 else None)


def certify_part(part, min_radius_of_curvature_pitch: float, string_diameter: float):
    """The convexity certificate of the part outline against the part's smallest
    radius of curvature (the problem's, which problem.pitch moved out by t/2)."""
    return certify(*part, (min_radius_of_curvature_pitch - 0.5 * string_diameter) * (1 - 1e-3))


def write_profile(out, part, pitch=None, prefix: str = "", marks: dict | None = None) -> None:
    """profile.csv/.dxf/.svg: the part outline; beside it, when the line has a
    diameter, the pitch curve (columns pitch_x_mm, pitch_y_mm; layer PITCH);
    ``marks`` (cam_report.marks): the string's anchor and the spar in the DXF."""
    cols = {"x_mm": part[0], "y_mm": part[1]}
    if pitch is not None:
        cols.update({"pitch_x_mm": pitch[0], "pitch_y_mm": pitch[1]})
    out.write_csv(f"{prefix}profile.csv", cols)
    write_dxf(out.path(f"{prefix}profile.dxf"), *part, pitch, marks)
    write_svg(out.path(f"{prefix}profile.svg"), *part, pitch)


def write_dxf(path, x, y, pitch=None, marks: dict | None = None) -> None:
    """One closed LWPOLYLINE, R2000, mm (with a pitch curve: the part on layer
    PART, the pitch curve on PITCH); ``marks``: a POINT on layer ANCHOR and a
    LINE on layer SPAR. Dates, GUIDs and ezdxf's marker are its
    fixed ones, so the same outline always gives the same bytes."""
    before = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True
    try:
        doc = ezdxf.new("R2000", setup=False)
        doc.units = ezdxf.units.MM
        doc.header["$MEASUREMENT"] = 1  # metric
        msp = doc.modelspace()
        if pitch is None:
            msp.add_lwpolyline(list(zip(precision.lengths(x), precision.lengths(y))), close=True)
        else:
            for layer, (px, py) in (("PART", (x, y)), ("PITCH", pitch)):
                doc.layers.add(layer)
                msp.add_lwpolyline(list(zip(precision.lengths(px), precision.lengths(py))), close=True, dxfattribs={"layer": layer})
        if marks:
            for layer in ("ANCHOR", "SPAR"):
                doc.layers.add(layer)
            msp.add_point(precision.lengths(marks["ANCHOR"]), dxfattribs={"layer": "ANCHOR"})
            msp.add_line(*(precision.lengths(p) for p in marks["SPAR"]), dxfattribs={"layer": "SPAR"})
        doc.saveas(path)
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = before


SVG_MARGIN = 0.5  # mm round the outline


def write_svg(path, x, y, pitch=None) -> None:
    """One closed path, 1 user unit = 1 mm (width and height in mm, viewBox in
    mm), y turned to point down as SVG's does; mm at precision.py's 6 decimals. With a
    pitch curve, a second path (id pitch, dashed) and the part's id part."""
    x, sy = np.asarray(x, float), -np.asarray(y, float)
    ex = x if pitch is None else np.concatenate([x, pitch[0]])
    ey = sy if pitch is None else np.concatenate([sy, -np.asarray(pitch[1], float)])
    x0, y0 = ex.min() - SVG_MARGIN, ey.min() - SVG_MARGIN
    w, h = np.ptp(ex) + 2 * SVG_MARGIN, np.ptp(ey) + 2 * SVG_MARGIN
    x0, y0, w, h = (precision.fixed(v, "mm") for v in (x0, y0, w, h))

    def path_of(px, py):
        return "M " + " L ".join(f"{precision.fixed(a, 'mm')} {precision.fixed(b, 'mm')}" for a, b in zip(px, py)) + " Z"

    part = f'  <path d="{path_of(x, sy)}" fill="none" stroke="black" stroke-width="0.02"/>\n'
    if pitch is not None:
        part = (part.replace("<path ", '<path id="part" ')
                + f'  <path id="pitch" d="{path_of(pitch[0], -np.asarray(pitch[1], float))}" fill="none" '
                  'stroke="grey" stroke-width="0.01" stroke-dasharray="0.1 0.05"/>\n')
    with open(path, "w", encoding="utf-8", newline="\n") as fh:
        fh.write('<?xml version="1.0" encoding="UTF-8"?>\n'
                 f'<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{w}mm" height="{h}mm" '
                 f'viewBox="{x0} {y0} {w} {h}">\n'
                 f'{part}</svg>\n')


def summary(o: CamOutcome, method: str, which: str, cert) -> dict:
    sol, deg, t = o.solution, np.degrees, o.string_diameter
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
        "min_radius_of_curvature_mm": float(np.min(o.profile(method).radius_of_curvature(phi))) - 0.5 * t,  # the part's
        "least_axis_distance_mm": least_axis_distance(o.profile(method)), "axle_min_mm": o.spec.axle_min,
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
        **({"string_diameter_mm": t, "support_function_is": "the pitch curve's; the part's is it less t/2"}
           if t > 0 else {}),
        **({"loaded": o.loaded} if o.loaded is not None else {}),
    }


def exported_certificate(o: CamOutcome, method: str):
    """The part outline as exported (at its pose at crank angle 0), its
    certificate, and the pitch curve (None for a line of no thickness)."""
    part, pitch = part_and_pitch(o.profile(method), float(o.kinematics(method).theta_left[0]), o.string_diameter)
    return *part, certify_part(part, o.spec.min_radius_of_curvature, o.string_diameter), pitch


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
    x, y, cert, pitch = exported_certificate(o, method)
    if method == "march" and o.march_failure:
        raise SolveFailed(f"{title}: {o.march_failure}; nothing written")
    if not cert.convex:
        raise SolveFailed(f"{title}: the {method} profile failed its convexity certificate; nothing written")
    least = least_axis_distance(o.profile(method))
    if least < o.spec.axle_min - AXLE_SLACK:
        raise SolveFailed(f"{title}: the {method} profile comes {least:.4g} mm from its axis, inside the "
                          f"{o.spec.axle_min:.4g} mm it must clear (axle radius + cam.axle_wall, "
                          "manufacturing.r1_min); nothing written")
    write_profile(out, (x, y), pitch, marks=marks(o.profile(method), o.kinematics(method)))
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
