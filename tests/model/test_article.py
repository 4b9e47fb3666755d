"""The article's numbers (Ye et al. 2023), within stated tolerances."""

import numpy as np
import pytest

from optdesign.model import Design, simulate
from optdesign.model.sweep import fit_line, sweep

# Table 3: r1, r3, d [mm] -> slope K [deg] and intercept B [deg] of stroke = K k_r + B.
TABLE3 = [
    (1.285, 1.785, 10.15, 112.5, 0.218),
    (1.0, 1.785, 10.15, 112.6, 0.1258),
    (1.3, 1.785, 10.15, 112.5, 0.2241),
    (1.6, 1.785, 10.15, 112.3, 0.3595),
    (1.285, 1.4, 10.15, 113.3, 0.1323),
    (1.285, 1.8, 10.15, 112.5, 0.2218),
    (1.285, 2.2, 10.15, 111.5, 0.3375),
    (1.285, 1.785, 8.0, 111.0, 0.6161),
    (1.285, 1.785, 10.0, 112.5, 0.233),
    (1.285, 1.785, 12.0, 113.2, 0.1065),
]
# The article does not say over which k_r it fitted; k_r in [1, 2] (11 points)
# reproduces all ten rows, so that is the range used here.
KR = np.linspace(1.0, 2.0, 11)
# Worst errors over the ten rows today (measured with this test's own sweep and
# fit): K 0.086 deg, B 0.0063 deg. The tolerances are about 3x those.
K_TOL, B_TOL = 0.25, 0.02


@pytest.mark.parametrize("r1,r3,d,K,B", TABLE3)
def test_table3_slope_and_intercept(r1, r3, d, K, B):
    # L = 34.7 cannot reach at d = 12, k_r = 2; L only shifts the angle
    # (test_string_length_only_shifts_the_angle), so give it room.
    base = Design(r0=1.4 * r1, r1=r1, r3=r3, d=d, L=2 * d + 20)
    s = sweep(base, "k_r", KR, points=720)
    fit = fit_line(KR, np.degrees(s.stroke_left))
    assert fit["K"] == pytest.approx(K, abs=K_TOL)
    assert fit["B"] == pytest.approx(B, abs=B_TOL)
    assert fit["rmse_deg"] < 0.05  # the law is a line: worst rmse today 0.041 deg


def test_table2_stroke_is_near_160_degrees(table2):
    """The article fixed 160 deg through its fitted law (Eq. 14) with r0 = 1.42 r1;
    Table 2 rounds to r0/r1 = 1.417, for which Eq. 14 gives 159.7 deg. We allow
    1 deg: the 0.3 deg rounding, plus Table 3's spread of intercepts (0.1-0.6 deg).
    Measured: 159.338 deg, 0.66 deg from 160 and 0.34 deg from Eq. 14's 159.675."""
    k = simulate(table2)
    assert np.degrees(k.stroke_left) == pytest.approx(160.0, abs=1.0)
    assert np.degrees(k.stroke_left) == pytest.approx(112.5 * 1.7 / 1.2 + 0.3, abs=0.5)


def test_table2_turning_points_near_171_and_351_degrees(table2):
    """Section 4: peaks at "about 171 and 351 deg" of crank, not 180 and 360.
    The article gives these only approximately (read off its plot), so the
    test allows 3 deg; the model's refined turning points are 173.03 and
    353.12 deg, about 2 deg later than the article's round figures."""
    k = simulate(table2)
    assert np.degrees(k.left.alpha_max) == pytest.approx(171, abs=3)
    assert np.degrees(k.left.alpha_min) == pytest.approx(351, abs=3)


def test_eq14_law_holds_near_table2(table2):
    """Eq. 14 was fitted at r1 = 1.285, r3 = 1.785, not at Table 2's r1 = 1.2,
    r3 = 1.9; there its worst error over these k_r is 0.42 deg today (at
    k_r = 1.8), so 0.6 deg is about 1.4x the measured error."""
    for kr in (1.1, 1.42, 1.8):
        k = simulate(table2.with_(r0=kr * table2.r1), 720)
        assert np.degrees(k.stroke_left) == pytest.approx(112.5 * kr + 0.3, abs=0.6)
