"""simulate's summary (what the CLI writes) against closed forms."""

import numpy as np
import pytest

from optdesign.model import Design, drive_loop, simulate


@pytest.mark.parametrize("d", [4.0, 10.15])
def test_point_bearing_summary(d):
    """r3 = 0: stroke 2 r0 / r1, and the turning points where the pin crosses
    the roller's tangents through the gear centre: pi - asin(r1/d) and
    -asin(r1/d). Errors today: 8.5e-14 deg and 5.7e-14 deg."""
    design = Design(1.7, 1.2, 0.0, d, 2 * d + 10)
    s = simulate(design, 720).summary()
    lag = np.degrees(np.arcsin(1.2 / d))
    assert s["stroke_left_deg"] == pytest.approx(np.degrees(2 * 1.7 / 1.2), abs=3e-13)
    assert s["stroke_right_deg"] == pytest.approx(np.degrees(2 * 1.7 / 1.2), abs=3e-13)
    assert s["left_theta_max_crank_deg"] == pytest.approx(180 - lag, abs=2e-13)
    assert s["left_theta_min_crank_deg"] == pytest.approx(360 - lag, abs=2e-13)
    assert s["extreme_crank_deg"] == pytest.approx([180 - lag, 360 - lag], abs=2e-13)
    assert s["points"] == 720 and s["design"] == design.as_dict()


def test_table2_summary_peak_and_mismatch_from_the_closure(table2):
    """Peak stuck/slack r1 spread(S) [um] and mismatch spread(S) [deg], S =
    theta_L(a) + theta_L(a - pi) on a fine grid (O(h^2) ~ 1e-11 rad, 1e-8 um): the
    peak, from refined extremes, agrees to 1.2e-8 um today."""
    s = simulate(table2, 3600).summary()
    fine = np.linspace(0, np.pi, 180001)
    p = table2.as_vector()
    S = drive_loop(fine, "left", *p).theta + drive_loop(fine - np.pi, "left", *p).theta
    assert s["stuck_slack_peak_um"] == pytest.approx(1e3 * 1.2 * np.ptp(S), abs=3.5e-8)
    # The 0.1 deg grid's spread falls short of the exact one by O(h^2): 3.5e-6 deg.
    assert s["mismatch_ptp_deg"] == pytest.approx(np.degrees(np.ptp(S)), abs=1.1e-5)
    assert s["stuck_slack_convention"].startswith("> 0 stuck")
