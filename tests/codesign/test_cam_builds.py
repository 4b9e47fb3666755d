"""The cam Monte Carlo (every build by the forward simulator), against one build at a time."""

import numpy as np
import pytest

from optdesign.cam.simulate import _simulate, best_length, simulate_cam
from optdesign.design.yield_ import cam_monte_carlo
from optdesign.geometry.support import FourierSupport
from optdesign.model import Design
from optdesign.problem.load import parse_problem
from tests.conftest import TABLE2

# a convex profile of order 6 near the ye2023 optimum's cam (Table 2 geometry)
A = np.array([1.2, -0.03, 0.012, 0.05, -0.01, -0.0015, -0.001])
B = np.array([0.0, 0.013, 0.06, -0.022, -0.0055, -0.01, 0.0027])


def problem(**tol):
    return parse_problem({"name": "t", "design": dict(TABLE2), "stroke": {"target_deg": 160.0, "tolerance_deg": 1.0},
                          "wing": {"redundancy": 0.85}, "tolerances": {"samples": 100, **tol}})


@pytest.mark.parametrize("tol", [{"r0": 0.02, "r1": 0.02, "d": 0.02, "L": 0.02, "cam_form": 0.01},
                                 pytest.param({"assembly": "fixed", "cam_form": 0.005}, marks=pytest.mark.slow)])
def test_cam_monte_carlo_equals_simulate_cam_build_by_build(tol):
    pr, design, prof = problem(**tol), Design(**TABLE2), FourierSupport(A, B)
    y = cam_monte_carlo(pr, prof, design, 20)
    AL, BL, AR, BR = y.coefficients
    b = y.builds
    phase = simulate_cam(prof, design, 360).phase if tol.get("assembly") == "fixed" else None
    worst = 0.0
    for i in range(20):
        left = Design(b.P[0, i], b.P[1, i], b.P[2, i], b.P[3, i], b.P[4, i])
        right = Design(b.PR[0, i], b.PR[1, i], b.PR[2, i], b.PR[3, i], b.PR[4, i])
        k = simulate_cam(FourierSupport(AL[:, i], BL[:, i]), left, 360,
                         right_profile=FourierSupport(AR[:, i], BR[:, i]), right_design=right, phase=phase)
        for got, want in ((b.stroke_deg[i], np.degrees(k.stroke_left)), (b.stroke_right_deg[i], np.degrees(k.stroke_right)),
                          (b.peak_um[i], 1e3 * k.stuck_slack_peak)):
            worst = max(worst, abs(got - want))
    # degrees and micrometres: the Monte Carlo's Newton stops at a step below BUILD_TOL (1e-5 rad), its
    # iterate then off by about the step squared (1e-10 rad: 2e-7 um here, at four times ye2023's tolerances)
    assert worst < 1e-6
    # the builds differ from each other: the form errors and part errors are drawn
    assert np.ptp(b.peak_um) > 0.1 and np.ptp(AL[3]) > 0


def _builds(y, i):
    b = y.builds
    AL, BL, AR, BR = y.coefficients
    return (FourierSupport(AL[:, i], BL[:, i]), Design(*b.P[:, i]),
            FourierSupport(AR[:, i], BR[:, i]), Design(*b.PR[:, i]))


@pytest.mark.parametrize("assembly", [{"phase": "fixed"}, {"phase": "adjusted", "precision_deg": 1.0}])
def test_cam_assembly_equals_per_build_simulation(assembly):
    # fixed: every build at the nominal build's pair sum S0, no build re-centred on its own mid-stroke;
    # adjusted within +-P: each build's best S0 plus its own phase error. The judge here is per-build
    # simulate_cam, and the peak is taken from its two theta arrays, not from its offset.
    pr = problem(r0=0.01, r1=0.01, d=0.01, L=0.02, cam_form=0.005, assembly=assembly)
    prof, design = FourierSupport(A, B), Design(**TABLE2)
    n = 20  # builds, each judged alone (the first test's number: a wrong assembly misses every build)
    y = cam_monte_carlo(pr, prof, design, n)
    S0 = simulate_cam(prof, design, 360).phase
    err = np.radians(assembly.get("precision_deg", 0.0)) * np.random.default_rng([0, 29]).uniform(-1, 1, n)
    worst = 0.0
    for i in range(n):
        pl, dl, prr, dr = _builds(y, i)
        k = simulate_cam(pl, dl, 360, right_profile=prr, right_design=dr)
        S = k.theta_left + k.theta_right
        centre = S0 if assembly["phase"] == "fixed" else k.phase
        peak = 1e3 * np.max(np.abs(k.arm * (centre + err[i] - S)))
        worst = max(worst, abs(y.builds.peak_um[i] - peak))
    assert worst < 1.0  # um (the bar; it is 1e-6 here)
    assert np.isfinite(y.builds.peak_um).all()


def test_twin_builds_reproduce_the_nominal_cam():
    pr = problem(r0=0, r1=0, r3=0, d=0, L=0)
    prof = FourierSupport(A, B)
    y = cam_monte_carlo(pr, prof, Design(**TABLE2), 3)
    k = simulate_cam(prof, Design(**TABLE2), 360)
    assert np.max(np.abs(y.builds.peak_um - 1e3 * k.stuck_slack_peak)) < 1e-9
    assert np.max(np.abs(y.builds.stroke_right_deg - np.degrees(k.stroke_left))) < 1e-9


@pytest.mark.slow
def test_best_length_by_bracketing_finds_the_fine_scans_length():
    # the fine scan: 121 lengths over the old scan's range (half a roller turn of string each way)
    prof, design = FourierSupport(A, B), Design(**TABLE2).with_(L=34.2)  # off the best length
    L = best_length(prof, design)
    span = np.pi * 2 * 1.2
    Ls = 34.2 + np.linspace(-span, span, 121)
    peaks = []
    for x in Ls:
        try:
            peaks.append(_simulate(prof, design, 360, x).stuck_slack_peak)
        except ValueError:
            peaks.append(np.inf)
    i = int(np.argmin(peaks))
    assert abs(L - Ls[i]) <= Ls[1] - Ls[0]
    assert _simulate(prof, design, 360, L).stuck_slack_peak <= min(peaks) + 1e-9


def test_best_length_keeps_the_wrap_limit():
    from optdesign.cam.simulate import max_wrap_of

    prof, design = FourierSupport(A, B), Design(**TABLE2)
    L0 = best_length(prof, design)
    w0 = max_wrap_of(simulate_cam(prof, design.with_(L=L0), 360).taut_left)
    limit = w0 - 0.3  # rad: the free best length wraps too far
    L1 = best_length(prof, design, limit)
    k1 = simulate_cam(prof, design.with_(L=L1), 360)
    assert max_wrap_of(k1.taut_left) <= limit
    assert L1 < L0 and k1.stuck_slack_peak >= simulate_cam(prof, design.with_(L=L0), 360).stuck_slack_peak
