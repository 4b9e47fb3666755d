"""Leftovers of the hostile pass (issues 24, 26): the line's diameter
tolerance (string.tolerance) in the first-order sigmas and back-offs, and
the loads' cam string length within cam.max_wrap_turns. Both tests failed
before their fix (the first order left the line out; loads passed no wrap limit)."""


import casadi as ca
import numpy as np
import pytest

from optdesign.design.propagation import first_order, sigma_of
from optdesign.design.yield_ import peak_first_order
from optdesign.model import simulate
from optdesign.problem import design_of, parse_problem

from ..conftest import TABLE2

# --- string.tolerance in the first order ---------------------------------------------------

LINE = {"string": {"diameter": 0.2, "tolerance": 0.02},
        "tolerances": {"r0": 0, "r1": 0, "r3": 0, "d": 0, "L": 0, "distribution": "uniform"}}


def _line_only():
    return parse_problem({"name": "t", "design": dict(TABLE2), **LINE,
                          "wing": {"redundancy": 0.85}, "bounds": {"L": {"lower": 20, "upper": 40}}})


def _moved(design, dt):
    """The design built with a line dt thicker: both pitch radii out by dt / 2."""
    return design.with_(r1=design.r1 + dt / 2, r3=design.r3 + dt / 2)


def test_first_order_stroke_sigma_holds_the_line_tolerance():
    p = _line_only()
    design = design_of(p)
    h = 1e-4
    slope = (simulate(_moved(design, h)).stroke_left - simulate(_moved(design, -h)).stroke_left) / (2 * h)
    expected = abs(np.degrees(slope)) * 0.02 / np.sqrt(3)  # uniform +-t: sigma t / sqrt(3)
    fo = first_order(p, design)
    assert expected > 0.05  # about 0.16 deg: a term the first order must not leave out
    assert fo["stroke"]["sigma"] == pytest.approx(expected, rel=2e-3)
    assert fo["sigma"]["stroke_min"] == pytest.approx(expected, rel=2e-3)  # what the back-offs read
    assert fo["stroke"]["share"]["string"] == pytest.approx(1.0)


def test_first_order_peak_sigma_holds_the_line_tolerance():
    p = _line_only()
    design = design_of(p)
    h = 1e-4
    slope = 1e3 * (simulate(_moved(design, h)).stuck_slack_peak - simulate(_moved(design, -h)).stuck_slack_peak) / (2 * h)
    pk = peak_first_order(p, design)
    assert pk["sigma_um"] == pytest.approx(abs(slope) * 0.02 / np.sqrt(3), rel=5e-3)
    assert pk["sigma_um"] > 0.05  # 0.08 um: zero when the line was left out


def test_the_robust_nlps_sigma_takes_the_line_as_the_numbers_do():
    J = np.array([[1.0, 2.0, -3.0, 0.5, 0.1], [0.0, 4.0, 1.0, 0.0, 0.0]])
    s, s_line = np.array([0.1, 0.2, 0.3, 0.4, 0.5]), 0.05
    by_hand = np.sqrt(((J * s) ** 2).sum(axis=1) + (0.5 * (J[:, 1] + J[:, 2]) * s_line) ** 2)
    X = ca.SX.sym("J", 2, 5)
    symbolic = ca.Function("s", [X], [sigma_of(X, s, s_line)])(J)
    assert np.asarray(symbolic).ravel() == pytest.approx(by_hand, rel=1e-12)
    assert sigma_of(J, s, s_line) == pytest.approx(by_hand, rel=1e-12)


# --- the loads' cam string length keeps the wrap limit ----------------------------------------

def test_the_loads_cam_roller_string_length_keeps_the_wrap_limit(monkeypatch):
    """loads --roller cam runs on the cam stage's transcription (a Study's, cam.run.transcribe),
    whose string length is the forward simulator's best assembly within cam.max_wrap_turns."""
    import optdesign.cam.run as cam_run

    p = parse_problem({"name": "t", "design": dict(TABLE2), "cam": {"max_wrap_turns": 0.75}})
    seen = {}
    monkeypatch.setattr(cam_run, "simulate_cam", lambda prof, des, assemble=True, max_wrap=None: seen.setdefault("w", max_wrap))
    cam_run._judge(p, "transcription", object(), design_of(p), True)
    assert seen["w"] == pytest.approx(2 * np.pi * 0.75)


# --- under a fixed assembly, yield.json says the first order is the adjusted one ----------------

@pytest.mark.parametrize("phase, said", [("fixed", True), ("adjusted", False)])
def test_yield_json_says_the_first_order_peak_is_the_adjusted_assemblys(phase, said):
    from optdesign.design.yield_ import yield_study
    from optdesign.report.robust_report import yield_record

    p = parse_problem({"name": "t", "design": dict(TABLE2), "wing": {"redundancy": 0.85},
                       "tolerances": {"samples": 200, "assembly": {"phase": phase, "precision_deg": 1.0}}})
    rec = yield_record(p, yield_study(p, design_of(p), "baseline", samples=200))
    peak = rec["variance_shares"]["stuck_slack_peak"]
    assert ("first_order_phase" in peak) is said  # absent under adjusted: yield.json as before, byte for byte
    if said:
        assert peak["first_order_phase"].startswith("adjusted")
