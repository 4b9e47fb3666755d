"""The article's march (Eqs. 20-26, optdesign/cam/march.py) checked step by
step against quantities rebuilt here from the closure model alone: the
roller's angle from the phase keeper (Eq. 22), the string's constant length
(Eq. 23) and Eq. 26's ray. A march turned the wrong way, or one that
mis-measures the wound string, fails these."""

import numpy as np
import pytest

from optdesign.cam.march import march
from optdesign.model import Design, drive_loop


def rebuilt(design, m):
    """For each step: the string's length from the crank pin to B_j and
    wound back to B_0 (Eq. 23), minus its length at step 0; and the angle of
    B_j off the circle's tangent point (Eq. 26), both in the roller frame at
    the roller angle Eq. 22 gives: the left roller mirrors the right's
    circle, theta_L(a) = S(a0) - theta_L(a - pi)."""
    p = design.with_(r3=0.0).as_vector()
    r0, d = design.r0, design.d
    a = m.alpha
    S0 = drive_loop(a[0], "left", *p).theta + drive_loop(a[0] - np.pi, "left", *p).theta
    theta = S0 - drive_loop(a - np.pi, "left", *p).theta
    cx, cy = r0 * np.cos(a) + d, r0 * np.sin(a)  # crank pin about the roller centre
    c, s = np.cos(theta), np.sin(theta)
    px, py = c * cx + s * cy, -s * cx + c * cy  # ... in the roller's own frame
    wound = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(m.x), np.diff(m.y)))])
    length = np.hypot(px - m.x, py - m.y) + wound
    off_ray = np.angle(np.exp(1j * (np.arctan2(m.y, m.x) - (drive_loop(a, "left", *p).psi_ext - theta))))
    return length - length[0], off_ray


@pytest.mark.parametrize("d", [10.15, 20.0])
def test_every_marched_point_keeps_the_string_length_on_eq26s_ray(d):
    """Where the ray meets the ellipse the string's length is exactly m0;
    where it misses (string too short, counted in March.misses) the point is
    the nearest approach and the string would have to be longer. Errors
    today: 6.4e-16 rad off the ray; the length, to the root finder's 1e-14."""
    design = Design(1.7, 1.2, 0.0, d, 2 * d + 14.4)
    m = march(design, 90)
    assert m.alpha[0] < m.alpha[-1] and m.alpha.size == 91
    extra, off_ray = rebuilt(design, m)
    assert np.max(np.abs(off_ray)) < 2e-15
    hit = np.abs(extra) < 1e-9
    assert np.count_nonzero(~hit) == m.misses
    assert 0 < m.misses < 30  # Table 2 today: 21 of 90
    assert np.all(extra[~hit] > 0)
    assert np.max(np.abs(extra[hit])) < 1e-12


def test_far_field_march_returns_the_circle():
    """With d >> r0 the circle already keeps both strings taut (mismatch ~ 1/d),
    so the marched points lie on the roller's circle to O(1/d): 0.038, 0.0040
    and 0.00041 mm off at d = 1e2, 1e3, 1e4 today."""
    off = []
    for d in (1e2, 1e3, 1e4):
        m = march(Design(1.7, 1.2, 0.0, d, 2 * d + 10), 90)
        off.append(np.max(np.abs(np.hypot(m.x, m.y) - 1.2)))
    ratios = np.array(off[:-1]) / np.array(off[1:])
    assert np.all((ratios > 8) & (ratios < 12)), off
    assert off[-1] < 1e-3
