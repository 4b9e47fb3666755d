"""Forward simulation of rollers with any convex profile: the judge of every cam.

For each crank angle, Newton solves the three closure equations of each
roller (cam.closure) for its taut angle, from the circle of the same mean
radius, with a homotopy from that circle where Newton alone does not
converge. Both rollers are computed from their own geometry; the right one
carries the same body, mounted point-symmetrically (the left turned by 180
degrees about the gear centre). Stuck/slack
is the mismatch of the two taut flapping angles times the strings' lever arm,
for the best assembly: the phase offset, and one string length for both.
"""

from dataclasses import dataclass
from functools import cache

import casadi as ca
import numpy as np
from scipy.optimize import minimize_scalar

from ..errors import NumericalError
from ..geometry.support import FourierSupport
from ..model import Design, drive_loop
from ..model.kinematics import crank_grid
from ..model.symbolic import string_needed
from .closure import coefficients, node_function


@cache
def newton_function(side: str, order: int, n: int) -> ca.Function:
    """(x[3xn], alpha[1xn], coefficients, p=[r0, r3, d, L]) -> (F, J columns, arm)."""
    x = ca.SX.sym("x", 3)
    a = ca.SX.sym("alpha")
    c = ca.SX.sym("c", 2 * order + 1)
    p = ca.SX.sym("p", 4)
    F, arm = node_function(side, order)(x, a, c, p)
    f = ca.Function("cam_newton", [x, a, c, p], [F, ca.reshape(ca.jacobian(F, x), 9, 1), arm])
    return f.map(n)


def circle_start(alpha, side, r, r0, r3, d, L):
    """[theta; psi_e; psi_c] of a circular roller of radius r: the warm start."""
    loop = drive_loop(alpha, side, r0, r, r3, d, L)
    return np.vstack([loop.theta, loop.psi_ext, loop.psi_crossed])


def solve_taut(profile: FourierSupport, alpha, side, r0, r3, d, L, x0=None, iters=30, tol=1e-12):
    """Taut (theta, psi_e, psi_c) at every alpha; raises if any fails to close."""
    alpha = np.asarray(alpha, float)
    n = alpha.size
    fn = newton_function(side, profile.order, n)
    p = [r0, r3, d, L]
    x = circle_start(alpha, side, float(profile.a[0]), r0, r3, d, L) if x0 is None else np.array(x0, float)
    target = coefficients(profile)
    base = coefficients(FourierSupport.circle(float(profile.a[0]), profile.order))
    for steps in (1, 4, 16):  # homotopy from the circle when Newton alone fails
        y = x.copy()
        ok = True
        for s in np.linspace(0, 1, steps + 1)[1:]:
            y, ok = _newton(fn, y, alpha, base + s * (target - base), p, iters, tol)
            if not ok:
                break
        if ok:
            return y
    raise NumericalError("the cam's string loop does not close at every crank angle (profile too far from the circle?)")


def _newton(fn, x, alpha, coeffs, p, iters, tol):
    row = alpha.reshape(1, -1)
    for _ in range(iters):
        F, J, _ = fn(x, row, coeffs, p)
        F = np.asarray(F)
        J = np.asarray(J).T.reshape(-1, 3, 3).transpose(0, 2, 1)  # column-major per point
        if not np.all(np.isfinite(F)):
            return x, False
        step = np.linalg.solve(J, F.T[:, :, None])[:, :, 0].T
        x = x - step
        if np.max(np.abs(step)) < tol:
            return x, True
    F = np.asarray(fn(x, row, coeffs, p)[0])
    return x, bool(np.all(np.abs(F) < 1e-9))


def arms(profile, x, side, alpha, r0, r3, d, L):
    fn = newton_function(side, profile.order, alpha.size)
    return np.asarray(fn(x, alpha.reshape(1, -1), coefficients(profile), [r0, r3, d, L])[2]).ravel()


def parabolic_extreme(values, pick):
    """Refined extreme of periodic samples by a parabola through three points."""
    i = int(pick(values))
    ym, y0, yp = values[i - 1], values[i], values[(i + 1) % values.size]
    den = ym - 2 * y0 + yp
    shift = 0.5 * (ym - yp) / den if den != 0 else 0.0
    return y0 - 0.25 * (ym - yp) * shift


@dataclass(frozen=True)
class CamKinematics:
    alpha: np.ndarray
    theta_left: np.ndarray
    theta_right: np.ndarray
    flap_left: np.ndarray
    flap_right: np.ndarray
    mismatch: np.ndarray  # flap_left - flap_right, best assembly [rad]
    arm: np.ndarray  # mean lever arm of the two rollers' strings [mm]
    stuck_slack: np.ndarray  # [mm], > 0 stuck
    stroke_left: float  # [rad]
    stroke_right: float
    L: float  # string length of the best assembly [mm]
    contact_left: np.ndarray  # roller-frame normal angle of the external strand's contact

    @property
    def stuck_slack_peak(self) -> float:
        return float(np.max(np.abs(self.stuck_slack)))


def _best_offset(m, w):
    """c minimising max |w (m - c)|: a convex function of c."""
    res = minimize_scalar(lambda c: np.max(np.abs(w * (m - c))), bounds=(m.min(), m.max()),
                          method="bounded", options={"xatol": 1e-13})
    return float(res.x)


def simulate_cam(profile: FourierSupport, design: Design, points: int = 3600,
                 assemble: bool = False) -> CamKinematics:
    """Both rollers carrying ``profile`` (roller frame, E at normal angle 0).

    The phase offset is always the best one. ``assemble``: also choose the
    common string length, which sets where on the profile the strings work:
    a scan over half a roller turn of string each way from design.L, then a
    bounded refinement."""
    if points % 2:
        raise ValueError("points must be even (the right roller is read half a turn later)")
    if not assemble:
        return _simulate(profile, design, points, design.L)
    return _simulate(profile, design, points, best_length(profile, design))


def best_length(profile: FourierSupport, design: Design, scan: int = 24) -> float:
    def peak(L):
        try:
            return _simulate(profile, design, 360, L).stuck_slack_peak
        except ValueError:  # the loop does not close at that length
            return np.inf

    span = np.pi * 2 * float(profile.a[0])  # half a roller turn on each strand
    Ls = design.L + np.linspace(-span, span, scan + 1)
    Ls = Ls[Ls > float(string_needed(design.r0, float(profile.a[0]), design.r3, design.d))]
    peaks = np.array([peak(L) for L in Ls])
    i = int(np.argmin(peaks))
    step = Ls[1] - Ls[0] if Ls.size > 1 else 1.0
    res = minimize_scalar(peak, bounds=(Ls[i] - step, Ls[i] + step), method="bounded",
                          options={"xatol": 1e-6})
    return float(res.x) if res.fun <= peaks[i] else float(Ls[i])


def _simulate(profile, design, points, L):
    alpha = crank_grid(points)
    r0, r3, d = design.r0, design.r3, design.d
    xl = solve_taut(profile, alpha, "left", r0, r3, d, L)
    # Point symmetry: the right roller carries the same body, and its angle
    # at alpha is the left's at alpha - pi, plus pi.
    xr = solve_taut(profile, alpha, "right", r0, r3, d, L)
    th_l, th_r = xl[0], xr[0]
    flap_l = -(th_l - 0.5 * (th_l.max() + th_l.min()))
    raw = flap_l - th_r
    w = 0.5 * (arms(profile, xl, "left", alpha, r0, r3, d, L) + arms(profile, xr, "right", alpha, r0, r3, d, L))
    c = _best_offset(raw, w)
    mismatch = raw - c
    flap_r = th_r + c
    hi_l, lo_l = parabolic_extreme(th_l, np.argmax), parabolic_extreme(-th_l, np.argmax)
    hi_r, lo_r = parabolic_extreme(th_r, np.argmax), parabolic_extreme(-th_r, np.argmax)
    return CamKinematics(
        alpha=alpha, theta_left=th_l, theta_right=th_r, flap_left=flap_l, flap_right=flap_r,
        mismatch=mismatch, arm=w, stuck_slack=-w * mismatch,
        stroke_left=hi_l + lo_l, stroke_right=hi_r + lo_r, L=L,
        contact_left=xl[1] - xl[0],
    )
