"""Loads on the cam stage's transcription cam of the article's Table 2 design."""

import numpy as np
import pytest

from optdesign.cam.simulate import solve_taut
from optdesign.loads.params import load_model
from optdesign.loads.rollers import CamRoller, CircleRoller
from optdesign.loads.run import solve_loads
from optdesign.model.kinematics import crank_grid
from optdesign.problem import design_of


@pytest.fixture(scope="module")
def cam(shipped_study):
    """The loads stage's cam of Table 2 (ye2023's baseline): the cam stage's
    transcription at its judged best length, the session's (test_shipped_and_limits.py's too)."""
    design, profile = shipped_study("ye2023").made_cam("baseline")
    return CamRoller(profile, design, design.L)


@pytest.mark.slow  # a full cam synthesis (transcription, march, judge), tens of seconds
def test_cam_stretch_is_the_simulators_length_residual(cam):
    """The expansion about the taut angle against the forward simulator's
    string-length residual with both tangencies solved, over +-0.05 rad of
    roller turn (stretch up to 0.14 mm): measured 6e-4 of it, held to 2e-3."""
    d = cam.design
    a = crank_grid(72)
    for side in ("left", "right"):
        x = solve_taut(cam.profile, a, side, d.r0, d.r3, d.d, cam.L)
        for D in (-0.05, -0.01, 0.02, 0.05):
            exact = cam.exact_stretch(a, x[0] + D, side, x)
            approx = cam.stretch(a, x[0] + D, side, 0.0)
            assert np.max(np.abs(exact - approx)) < 2e-3 * np.max(np.abs(exact))


@pytest.mark.slow  # a full cam synthesis (transcription, march, judge), tens of seconds
def test_circle_needs_more_rms_crank_torque_than_the_cam(ye2023, cam):
    """Table 2 at ye2023's operating point, under both drives (four judged solves, ~100 s: slow)."""
    d = design_of(ye2023)
    for drive in ("frequency", "voltage"):
        m = load_model(ye2023, drive)
        circle = solve_loads(ye2023, CircleRoller(d), m).summary()
        camr = solve_loads(ye2023, cam, m).summary()
        assert circle["crank_torque_rms_Nmm"] > camr["crank_torque_rms_Nmm"]
        assert circle["power_mean_mW"] > camr["power_mean_mW"]


@pytest.mark.slow  # a full cam synthesis (transcription, march, judge), tens of seconds
def test_cam_tensions_are_point_symmetric(ye2023, cam):
    r = solve_loads(ye2023, cam, load_model(ye2023, "frequency"))
    T_l, T_r = r.judged.series("T_left"), r.judged.series("T_right")
    half = T_l.size // 2
    np.testing.assert_allclose(np.roll(T_r, -half), T_l, rtol=0, atol=5e-3 * T_l.max())
