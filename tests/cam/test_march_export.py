"""The article's march (Eqs. 20-26), made convex by the QP and fitted on
Fourier harmonics, gives an exportable profile: the Fourier fit keeps the
QP's convexity and minimum radius of curvature (a plain truncated series
does not: its Gibbs ripples near the QP's straight stretches turn h + h''
negative)."""

import numpy as np
import pytest

from optdesign.cam.march import march_profile
from optdesign.cam.run import cam_spec, march_cam
from optdesign.cam.smoothing import certify, fit_support_convex, polar_to_xy, smooth_convex
from optdesign.geometry.support import fit_support, support_of_points
from optdesign.problem import design_of, load_problem
from optdesign.report.cam_report import outline

from ..conftest import PROBLEMS

SHIPPED = sorted(PROBLEMS.glob("*.yaml"))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_march_profile_of_every_shipped_problem_is_certified_convex(path):
    problem = load_problem(path)
    design = design_of(problem)
    spec = cam_spec(problem, design)
    profile, _ = march_cam(design, problem.cam.march_steps, spec)
    roc = spec.min_radius_of_curvature
    cert = certify(*outline(profile, 0.0), roc * (1 - 1e-3))  # the exporter's own test
    assert cert.convex and cert.meets_min_radius, cert
    phi = np.linspace(0, 2 * np.pi, 20000, endpoint=False)
    assert np.min(profile.radius_of_curvature(phi)) >= roc * (1 - 1e-3)


def test_the_convex_fit_stays_near_the_smoothed_march_polygon(ye2023):
    design = design_of(ye2023)
    spec = cam_spec(ye2023, design)
    rho = smooth_convex(march_profile(design, ye2023.cam.march_steps)[0], spec.min_radius_of_curvature)
    x, y = polar_to_xy(rho)
    fit = fit_support_convex(x, y, 24, spec.min_radius_of_curvature)
    phi = np.linspace(0, 2 * np.pi, 4096, endpoint=False)
    err = np.max(np.abs(fit.h(phi) - support_of_points(x, y, phi)))
    # measured 0.025 mm at K = 24 (the march's corner where it meets the circle
    # cannot be followed by 24 harmonics with h + h'' >= 0.3 mm); 2x margin
    assert err < 0.05
    # the plain truncated series is not convex here: what this fit replaces
    plain = fit_support(x, y, 24)
    assert np.min(plain.radius_of_curvature(phi)) < 0


def test_a_convex_fit_of_a_smooth_convex_curve_is_the_plain_fit():
    t = np.linspace(0, 2 * np.pi, 2000, endpoint=False)
    x, y = 1.3 * np.cos(t), 1.1 * np.sin(t)  # ellipse: radius of curvature >= 1.1^2/1.3 = 0.93 mm
    plain, convex = fit_support(x, y, 16), fit_support_convex(x, y, 16, 0.3)
    np.testing.assert_allclose(convex.a, plain.a, rtol=0, atol=1e-6)
    np.testing.assert_allclose(convex.b, plain.b, rtol=0, atol=1e-6)



@pytest.mark.slow  # a full cam synthesis (transcription, march, judge), tens of seconds
def test_cam_method_march_exports_and_says_so(small, capsys):
    """`cam --method march` exited 3 on every shipped problem. It exports now,
    and its one line says that it misses the stroke."""
    import json

    from optdesign.cli import main

    tmp, f = small
    out = tmp / "march"
    assert main(["cam", str(f), "--method", "march", "-o", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["method"] == "march" and s["certificate"]["convex"] and s["certificate"]["meets_min_radius"]
    m = s["march"]
    assert m["exportable"] is True and m["why_not"] is None
    # the march holds no stroke: -0.89 deg here (90 steps) with its string cut to wrap at most
    # cam.max_wrap_turns = 1; -13.25 deg at 3 turns, where its best length winds more (issue 26)
    assert m["holds_the_stroke"] is False and m["stroke_change_deg"] < -0.5
    for name in ("profile.csv", "profile.dxf", "profile.svg", "cam.pdf"):
        assert (out / name).stat().st_size > 0
    assert f"the march does NOT hold the stroke: {m['stroke_change_deg']:+.2f} deg" in capsys.readouterr().out
