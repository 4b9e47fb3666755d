"""The article's cam construction (Section 5, Eqs. 20-26): the baseline.

Point bearing. Between the crank angle alpha0 (midway between the turning
points, where both rollers sit on their circles) and the turning point
alpha2, the left roller is turned by the phase keeper to mirror the right
roller's circular motion, while its own string must stay taut at constant
length m0 = |C B| + arc(A B) (Eq. 23). Marching in n steps, the next tangent
point B_k lies on an ellipse with foci B_(k-1) and C_k (Eq. 25); the
article closes the choice with Eq. 26: B_k sits at the polar angle of the
circle's tangent point at that crank angle. The marched points replace the
circle over the angles they cover; the rest stays circular. The article's
hand smoothing is replaced by the convex QP (cam.smoothing).
"""

from dataclasses import dataclass

import numpy as np

from ..model import JUDGE_POINTS, Design, drive_loop, simulate
from ..precision import ANGLE_TIE


@dataclass(frozen=True)
class March:
    x: np.ndarray  # marched tangent points, roller frame (E at normal angle 0)
    y: np.ndarray
    alpha: np.ndarray  # crank angles of the steps [rad]
    retreats: int  # steps whose point went back in polar angle ("tangent point retreat")
    misses: int  # steps where the ray of Eq. 26 misses the ellipse of Eq. 25 (string too short)


def ray_meets_ellipse(f, previous, lo, hi):
    """Radius on the ray where f = 0, nearest ``previous``; the ray meets the
    ellipse twice or not at all. Missing it, take the nearest approach."""
    from scipy.optimize import brentq, minimize_scalar  # heavy (1-2 s): imported where used, so the CLI starts fast
    best = minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
    if best.fun > 0:
        return float(best.x), 1
    roots = [brentq(f, a, b, xtol=1e-14) for a, b in ((lo, best.x), (best.x, hi)) if f(a) * f(b) < 0]
    if not roots:
        return float(best.x), 0
    return min(roots, key=lambda r: abs(r - previous)), 0


def _rot(angle, x, y):
    c, s = np.cos(angle), np.sin(angle)
    return c * x - s * y, s * x + c * y


def march(design: Design, steps: int) -> March:
    point = design.with_(r3=0.0)
    r0, r1, d = point.r0, point.r1, point.d
    k = simulate(point, JUDGE_POINTS)
    a_lo, a_hi = k.left.alpha_min, k.left.alpha_max  # point bearing: half a turn apart
    if a_hi < a_lo:
        a_hi += 2 * np.pi
    alpha0, alpha2 = 0.5 * (a_lo + a_hi), a_hi
    alpha = np.linspace(alpha0, alpha2, steps + 1)

    def circle(a):
        return drive_loop(np.asarray(a, float), "left", *point.as_vector())

    # The left roller mirrors the right's circle (phase keeper): S = const.
    theta_right = drive_loop(alpha - np.pi, "left", *point.as_vector()).theta
    theta = circle(alpha0).theta + theta_right[0] - theta_right
    c = circle(alpha)
    # World points: crank pin C, circle tangent point angle (Eq. 26's rule).
    cx, cy = r0 * np.cos(alpha) + d, r0 * np.sin(alpha)  # relative to the roller centre
    tangent_angle = c.psi_ext

    bx = [r1 * np.cos(tangent_angle[0])]
    by = [r1 * np.sin(tangent_angle[0])]
    m0 = np.hypot(cx[0] - bx[0], cy[0] - by[0])  # at alpha0, A = B_0
    wound, misses = 0.0, 0
    for j in range(1, steps + 1):
        # Work in the roller frame at step j: earlier points turn with the roller.
        turn = theta[j] - theta[0]
        px, py = _rot(-turn, cx[j], cy[j])
        ang = tangent_angle[j] - turn
        prev_x, prev_y = bx[-1], by[-1]
        s = m0 - wound

        def ellipse(rho, ang=ang, px=px, py=py, prev_x=prev_x, prev_y=prev_y, s=s):
            qx, qy = rho * np.cos(ang), rho * np.sin(ang)
            return np.hypot(px - qx, py - qy) + np.hypot(qx - prev_x, qy - prev_y) - s

        rho, short = ray_meets_ellipse(ellipse, np.hypot(prev_x, prev_y), 0.05 * r1, 5.0 * r1)
        misses += short
        bx.append(rho * np.cos(ang))
        by.append(rho * np.sin(ang))
        wound += np.hypot(bx[-1] - prev_x, by[-1] - prev_y)
    # Roller frame as the simulator has it: E at normal angle 0, turned by theta.
    x, y = _rot(-theta[0], np.array(bx), np.array(by))
    ang = np.unwrap(np.arctan2(y, x))
    retreats = int(np.sum(np.diff(ang) * np.sign(ang[-1] - ang[0]) < -ANGLE_TIE))  # not by noise
    return March(x, y, alpha, retreats, misses)


def march_profile(design: Design, steps: int, samples: int = 720):
    """Polar samples (at uniform angles, roller frame) of the circle with the
    marched stretch in place of its arc."""
    m = march(design, steps)
    psi = 2 * np.pi * np.arange(samples) / samples
    rho = np.full(samples, design.r1)
    ang = np.arctan2(m.y, m.x)
    r = np.hypot(m.x, m.y)
    a = np.unwrap(ang)
    lo, hi = min(a[0], a[-1]), max(a[0], a[-1])
    order = np.argsort(a)
    inside = ((psi - lo) % (2 * np.pi)) <= (hi - lo)
    rho[inside] = np.interp(lo + (psi[inside] - lo) % (2 * np.pi), a[order], r[order])
    return rho, m
