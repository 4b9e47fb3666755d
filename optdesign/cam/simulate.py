"""Forward simulation of rollers with any convex profile: the judge of every cam.

For each crank angle, Newton solves the three closure equations of each
roller (cam.closure) for its taut angle, from the circle of the same mean
radius (best_length's search: from the state at a nearby string length),
with a homotopy from that circle where Newton alone does not converge. Both
rollers are computed from their own geometry; the right one carries the same
body, mounted point-symmetrically (the left turned by 180 degrees about the
gear centre). Stuck/slack is the mismatch of the two taut flapping angles times the strings' lever arm,
for the best assembly: the phase offset, and one string length for both.
"""

from dataclasses import dataclass, field
from functools import cache

import casadi as ca
import numpy as np

from ..errors import NumericalError
from ..geometry.support import FourierSupport
from ..model import Design, assembly, drive_loop
from ..model.kinematics import crank_grid
from ..model.symbolic import string_needed
from .closure import bearing_offset, coefficients, node_function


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
    """[theta; psi_e; psi_c] of a circular roller of radius r: Newton's start."""
    loop = drive_loop(alpha, side, r0, r, r3, d, L)
    return np.vstack([loop.theta, loop.psi_ext, loop.psi_crossed])


# How far (rad) a warm start's solution may lie from it: best_length's steps
# move the state by 0.1-0.7 rad (its bracket's steps grow 1.618x); a root a
# turn away is another closure. And the Newton steps a warm start may take.
WARM_REACH = 1.0
WARM_ITERS = 10


def solve_taut(profile: FourierSupport, alpha, side, r0, r3, d, L, x0=None, iters=30, tol=1e-12, warm=None):
    """Taut (theta, psi_e, psi_c) at every alpha; raises if any fails to close.
    ``x0``: the homotopy's start (default: the circle's state); ``warm``: the
    state of a nearby solve (another L), where Newton starts first. Newton runs
    on the closure in numpy (_closure_and_jacobian: 14-20x faster than the
    mapped CasADi node function, the same residuals to 1e-14)."""
    alpha = np.asarray(alpha, float)
    p = (r0, r3, d, L)
    target = coefficients(profile)
    if warm is not None:  # kept only near its start: far off, Newton can close on another root
        try:
            y, ok = _newton(side, profile.order, np.array(warm, float), alpha, target, p, min(iters, WARM_ITERS), tol)
        except np.linalg.LinAlgError:  # a singular Jacobian on the way: start from the circle
            ok = False
        if ok and np.max(np.abs(y - warm)) < WARM_REACH:
            return y
    x = circle_start(alpha, side, float(profile.a[0]), r0, r3, d, L) if x0 is None else np.array(x0, float)
    base = coefficients(FourierSupport.circle(float(profile.a[0]), profile.order))
    for steps in (1, 4, 16):  # homotopy from the circle when Newton alone fails
        y = x.copy()
        ok = True
        for s in np.linspace(0, 1, steps + 1)[1:]:
            y, ok = _newton(side, profile.order, y, alpha, base + s * (target - base), p, iters, tol)
            if not ok:
                break
        if ok:
            return y
    raise NumericalError("the cam's string loop does not close at every crank angle (profile too far from the circle?)")


def _columns(order: int, coeffs):
    """[a0..aK, b1..bK] as the (K + 1, 1) columns A, B that _closure_and_jacobian takes."""
    c = np.asarray(coeffs, float)
    return c[: order + 1, None], np.concatenate([[0.0], c[order + 1 :]])[:, None]


def _jacobian(J) -> np.ndarray:
    """_closure_and_jacobian's J entries as (m, 3, 3) matrices (its two zeros filled in)."""
    j00, j01, j10, j12, j20, j21, j22 = J
    zero = np.zeros_like(j00)
    return np.stack([np.stack([j00, j01, zero]), np.stack([j10, zero, j12]),
                     np.stack([j20, j21, j22])]).transpose(2, 0, 1)


def _newton(side, order, x, alpha, coeffs, p, iters, tol):
    A, Bc = _columns(order, coeffs)
    for _ in range(iters):
        F, J, _ = _closure_and_jacobian(x, alpha, side, A, Bc, *p)
        if not np.all(np.isfinite(F)):
            return x, False
        step = np.linalg.solve(_jacobian(J), F.T[:, :, None])[:, :, 0].T
        x = x - step
        if np.max(np.abs(step)) < tol:
            return x, True
    F = _closure_and_jacobian(x, alpha, side, A, Bc, *p)[0]
    return x, bool(np.all(np.abs(F) < 1e-9))


def arms(profile, x, side, alpha, r0, r3, d, L):
    """The lever arm h(psi_e - theta) + h(psi_c - theta) at every column of ``x``."""
    A, Bc = _columns(profile.order, coefficients(profile))
    return np.asarray(_closure_and_jacobian(np.asarray(x, float), np.asarray(alpha, float), side, A, Bc,
                                            r0, r3, d, L)[2], float).ravel()


def parabolic_extremes(values, pick):
    """Refined extreme of each row of periodic samples (..., n) by a parabola
    through the extreme sample and its two neighbours."""
    v = np.atleast_2d(values)
    n = v.shape[-1]
    i = pick(v, axis=-1)
    rows = np.arange(v.shape[0])
    ym, y0, yp = v[rows, i - 1], v[rows, i], v[rows, (i + 1) % n]
    den = ym - 2 * y0 + yp
    with np.errstate(invalid="ignore", divide="ignore"):
        shift = np.where(den != 0, 0.5 * (ym - yp) / den, 0.0)
    return y0 - 0.25 * (ym - yp) * shift


def parabolic_extreme(values, pick):
    """Refined extreme of periodic samples by a parabola through three points."""
    return float(parabolic_extremes(np.asarray(values)[None, :], pick)[0])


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
    offset: float = 0.0  # phase offset of the assembly: mismatch = flap_left - theta_right - offset
    taut_left: np.ndarray | None = field(default=None, repr=False)  # [theta; psi_e; psi_c] of the left roller

    @property
    def stuck_slack_peak(self) -> float:
        return float(np.max(np.abs(self.stuck_slack)))

    @property
    def phase(self) -> float:
        """The assembly's pair sum S0 = theta_L + theta_R where the mismatch is
        zero (mismatch = S0 - theta_L - theta_R): what a fixed assembly keeps."""
        return float(self.theta_left[0] + self.flap_left[0] - self.offset)


def best_offsets(m, w, iters: int = 64):
    """c minimising max |w (m - c)| along the last axis (a convex function of
    c, for every row at once): where the largest w (m - c) meets the largest
    w (c - m). m, w: (..., points); returns (...). Each is the meeting point of
    two lines (_crossing); rows whose lines have not settled after a few
    steps are bisected (``iters`` halvings)."""
    m, w = np.asarray(m, float), np.broadcast_to(np.asarray(w, float), np.shape(m))
    c, settled = _crossing(m, w)
    if not settled.all():
        rows = ~settled
        c[rows] = _bisected(m[rows], w[rows], iters)
    return c


CROSSING_STEPS = 8


def _crossing(m, w):
    """Newton on the two upper envelopes, which are piecewise linear: from the
    mid-range, the meeting point of the lines that are largest at c, until those
    lines stay the same (then c is where the envelopes meet: the optimum).
    Returns (c, settled); 3 steps as a rule, against bisection's 64."""
    c = 0.5 * (m.max(axis=-1) + m.min(axis=-1))
    settled = np.zeros(c.shape, bool)
    for _ in range(CROSSING_STEPS):
        up = w * (m - c[..., None])
        i, j = np.argmax(up, axis=-1)[..., None], np.argmin(up, axis=-1)[..., None]
        wi, wj = np.take_along_axis(w, i, -1)[..., 0], np.take_along_axis(w, j, -1)[..., 0]
        mi, mj = np.take_along_axis(m, i, -1)[..., 0], np.take_along_axis(m, j, -1)[..., 0]
        new = (wi * mi + wj * mj) / (wi + wj)
        settled = np.abs(new - c) <= 1e-15 * (1.0 + np.abs(c))
        c = new
        if settled.all():
            break
    return c, settled


def _bisected(m, w, iters):
    """The same c by bisection on the sign of the envelopes' difference."""
    lo, hi = m.min(axis=-1), m.max(axis=-1)
    for _ in range(iters):
        c = 0.5 * (lo + hi)
        up = np.max(w * (m - c[..., None]), axis=-1) > np.max(w * (c[..., None] - m), axis=-1)
        lo, hi = np.where(up, c, lo), np.where(up, hi, c)
    return 0.5 * (lo + hi)


def _best_offset(m, w):
    return float(best_offsets(m, w))


def simulate_cam(profile: FourierSupport, design: Design, points: int = 3600,
                 assemble: bool = False, right_profile: FourierSupport | None = None,
                 right_design: Design | None = None, phase: float | None = None,
                 max_wrap: float | None = None) -> CamKinematics:
    """Both rollers, the left carrying ``profile`` (roller frame, E at normal angle 0).

    ``right_profile``/``right_design``: the right roller's own part (a built
    copy: its profile, its d and string L; the bearing's r0, r3 are
    ``design``'s); default the point-symmetric twin. The phase offset is the
    best one, or the one that holds the pair sum ``phase`` (a fixed
    assembly: CamKinematics.phase of the nominal build). ``assemble``: also
    choose the common string length of twins (best_length, within
    ``max_wrap``), which sets where on the profile the strings work."""
    if points % 2:
        raise ValueError("points must be even (the right roller is read half a turn later)")
    L = best_length(profile, design, max_wrap) if assemble else design.L
    rprof = profile if right_profile is None else right_profile
    rd = design.with_(L=L) if right_design is None else right_design
    return _simulate(profile, design, points, L, rprof, rd.d, rd.L, phase)


COARSE = 12  # lengths of the coarse look over half a roller turn each way (at COARSE_POINTS)
COARSE_POINTS = 120
BRACKET_STEP = 0.05  # of half a roller turn of string: the first step of the bracket


def max_wrap_of(taut) -> float:
    """The largest wrap of either strand from its anchor E over the turn [rad]
    (taut: [theta; psi_e; psi_c]); the NLPs' ``wrap`` rows hold the same."""
    return float(np.max(np.maximum(taut[0] - taut[1], taut[0] - taut[2])))


def best_length(profile: FourierSupport, design: Design, max_wrap: float | None = None) -> float:
    """The string length of the best assembly (smallest peak stuck/slack at
    360 crank angles). A coarse look (COARSE lengths over half a roller turn
    of string each way, at COARSE_POINTS crank angles) picks the valley;
    from its best length, a downhill walk by growing steps brackets the
    minimum, and Brent's method closes in. A string too short to close
    counts as an infinite peak. ``max_wrap`` [rad]: a length whose strand
    wraps more is shortened (within_wrap)."""
    from scipy.optimize import minimize_scalar  # heavy (1-2 s): imported where used, so the CLI starts fast
    solved = {}  # L -> the left roller's taut state at 360 points: Newton's start at the next L

    def peak(L, points=360):
        start = solved[min(solved, key=lambda s: abs(s - L))] if points == 360 and solved else None
        try:
            k = _simulate(profile, design, points, L, mirrored=True, warm=start)
        except ValueError:  # the loop does not close at that length
            return np.inf
        if points == 360:
            solved[L] = k.taut_left
        return k.stuck_slack_peak

    r = float(profile.a[0])
    span = np.pi * 2 * r
    floor = float(string_needed(design.r0, r, design.r3, design.d))
    Ls = design.L + np.linspace(-span, span, COARSE + 1)
    Ls = Ls[Ls > floor]
    a = float(Ls[int(np.argmin([peak(x, COARSE_POINTS) for x in Ls]))]) if Ls.size else design.L
    step = BRACKET_STEP * span
    b = a + step
    fa, fb = peak(a), peak(b)
    if fb > fa:
        a, b, fa, fb = b, a, fb, fa
    c = b + 1.618 * (b - a)
    fc = peak(c) if c > floor else np.inf
    while fc < fb:
        a, b, fa, fb = b, c, fb, fc
        c = b + 1.618 * (b - a)
        fc = peak(c) if c > floor else np.inf
    lo, hi = max(min(a, c), floor + 1e-9), max(a, c)  # never below the shortest string that reaches
    # bounded Brent inside the bracket (it needs no strict f(b) < f(a), f(c), which flat ends break)
    res = minimize_scalar(peak, bounds=(lo, hi), method="bounded", options={"xatol": 1e-6, "maxiter": 25})
    best = float(res.x) if res.fun <= fb else float(b)
    return best if max_wrap is None else within_wrap(profile, design, best, max_wrap, floor)


def within_wrap(profile: FourierSupport, design: Design, L: float, max_wrap: float, floor: float) -> float:
    """``L`` or, when a strand wraps more than ``max_wrap``, a shorter string:
    whole turns less (4 pi r of string: the strings work on the same arcs, so
    the same peak) while every strand stays wound, else the length that puts
    the largest wrap on the limit (a strand's wrap moves 1 rad per 2 r of string)."""
    r = float(profile.a[0])

    def wrap(x):
        return max_wrap_of(_simulate(profile, design, 360, x, mirrored=True).taut_left)

    w = wrap(L)
    if w <= max_wrap:
        return L
    for turns in (1, 2, 3):
        x = L - turns * 4 * np.pi * r
        if x <= floor:
            break
        k = _simulate(profile, design, 360, x, mirrored=True)
        low = float(np.min(np.minimum(k.taut_left[0] - k.taut_left[1], k.taut_left[0] - k.taut_left[2])))
        if max_wrap_of(k.taut_left) <= max_wrap and low >= 0:
            return float(x)
    for _ in range(3):  # Newton steps on the nearly linear wrap(L), ending just inside the limit
        L -= (w - max_wrap) * 2 * r + 1e-9
        w = wrap(L)
    return float(L)


def _simulate(profile, design, points, L, right_profile=None, right_d=None, right_L=None, phase=None,
              mirrored=False, warm=None):
    """Both rollers solved on their own parts; ``mirrored`` (a twin only, for
    best_length's search): the right roller from the left by point symmetry,
    its state half a turn later plus pi (they agree to 1e-15; the judged
    simulation solves both, so a test of the symmetry can still fail).
    ``warm``: the left roller's state at a nearby L, Newton's first start."""
    if mirrored and points % 2:
        raise ValueError("points must be even to read the right roller half a turn later")
    alpha = crank_grid(points)
    r0, r3, d = design.r0, design.r3, design.d
    rprof = profile if right_profile is None else right_profile
    rd, rL = (d if right_d is None else right_d), (L if right_L is None else right_L)
    xl = solve_taut(profile, alpha, "left", r0, r3, d, L, warm=warm)
    arm_l = arms(profile, xl, "left", alpha, r0, r3, d, L)
    if mirrored and right_profile is None and right_d is None and right_L is None:
        xr, arm_r = np.roll(xl, points // 2, axis=1) + np.pi, np.roll(arm_l, points // 2)
    else:
        xr = solve_taut(rprof, alpha, "right", r0, r3, rd, rL)
        arm_r = arms(rprof, xr, "right", alpha, r0, r3, rd, rL)
    th_l, th_r = xl[0], xr[0]
    mid = 0.5 * (th_l.max() + th_l.min())
    flap_l = -(th_l - mid)
    raw = flap_l - th_r
    w = 0.5 * (arm_l + arm_r)
    c = _best_offset(raw, w) if phase is None else mid - phase
    mismatch = raw - c
    flap_r = th_r + c
    hi_l, lo_l = parabolic_extreme(th_l, np.argmax), parabolic_extreme(-th_l, np.argmax)
    hi_r, lo_r = parabolic_extreme(th_r, np.argmax), parabolic_extreme(-th_r, np.argmax)
    return CamKinematics(
        alpha=alpha, theta_left=th_l, theta_right=th_r, flap_left=flap_l, flap_right=flap_r,
        mismatch=mismatch, arm=w, stuck_slack=w * mismatch,
        stroke_left=hi_l + lo_l, stroke_right=hi_r + lo_r, L=L,
        contact_left=xl[1] - xl[0], offset=c, taut_left=xl,
    )


# --- many builds at once: the cam Monte Carlo's judge ---------------------------

def _support(A, Bc, phi):
    """h, h' and the arc antiderivative H of columns' Fourier support
    functions at phi (m,): A, Bc (K+1, m). Harmonics by the angle-addition
    recurrence (two trig calls, whatever K); the same sums as FourierSupport.at.
    (h'' is not needed: the closure's Jacobian holds H' - h'' = h.)"""
    c1, s1 = np.cos(phi), np.sin(phi)
    h, dh = A[0] + 0.0 * phi, 0.0 * phi
    arc = A[0] * phi
    ck, sk = c1, s1
    for k in range(1, A.shape[0]):
        if k > 1:
            ck, sk = ck * c1 - sk * s1, sk * c1 + ck * s1
        a, b = A[k], Bc[k]
        ac, bs = a * ck, b * sk
        h += ac
        h += bs
        bc_as = b * ck - a * sk
        dh += k * bc_as if k > 1 else bc_as
        if k >= 2:
            arc -= (1.0 / k - k) * bc_as
    return h, dh, arc


def _closure_and_jacobian(x, alpha, side, A, Bc, r0, r3, d, L):
    """cam.closure.residuals in numpy over columns, with its exact Jacobian
    in (theta, psi_e, psi_c) written out: (F (3, m), J (m, 3, 3), lever arm)."""
    return _closure_at(x, _fixed_terms(alpha, side, A, Bc, r0, d), A, Bc, r3, L)


def _fixed_terms(alpha, side, A, Bc, r0, d):
    """What the closure of a column keeps through Newton: the bearing's offset
    (px, py) and E's arc antiderivative H(0) (no trig)."""
    px, py = bearing_offset(alpha, side, r0, d)
    k = np.arange(2, A.shape[0])[:, None]
    return px, py, -np.sum((1.0 / k - k) * Bc[2:], axis=0)


def _closure_at(x, fixed, A, Bc, r3, L):
    """_closure_and_jacobian from the columns' _fixed_terms."""
    theta, psi_e, psi_c = x
    px, py, h0 = fixed
    he, dhe, He = _support(A, Bc, psi_e - theta)
    hc, dhc, Hc = _support(A, Bc, psi_c - theta)
    ce, se, cc, sc = np.cos(psi_e), np.sin(psi_e), np.cos(psi_c), np.sin(psi_c)
    across_e, across_c = px * ce + py * se, px * cc + py * sc
    along_e, along_c = -px * se + py * ce, -px * sc + py * cc
    F = np.stack([across_e - (he - r3), across_c - (hc + r3),
                  (dhe - along_e) + (dhc - along_c) + r3 * (np.pi + psi_e - psi_c) + 2 * h0 - He - Hc - L])
    # J's rows: (dhe, along_e - dhe, 0), (dhc, 0, along_c - dhc), (he + hc, across_e + r3 - he, across_c - r3 - hc)
    J = (dhe, along_e - dhe, dhc, along_c - dhc, he + hc, across_e + r3 - he, across_c - r3 - hc)
    return F, J, he + hc


def _newton_step(F, J):
    """J^-1 F for the closure's Jacobian pattern (two zeros), by elimination."""
    j00, j01, j10, j12, j20, j21, j22 = J
    u, v = j21 / j01, j22 / j12
    dth = (F[2] - u * F[0] - v * F[1]) / (j20 - u * j00 - v * j10)
    return np.stack([dth, (F[0] - j00 * dth) / j01, (F[1] - j10 * dth) / j12])


def solve_taut_batch(side, A, Bc, alpha, r0, r3, d, L, x0, iters: int = 30, tol: float = 1e-12):
    """Newton on the closure of many (build, crank angle) columns at once, in
    numpy: A, Bc (K+1, m) the columns' support coefficients, alpha and the
    dimensions (m,) or scalars, x0 (3, m). Returns (x, converged mask, lever arm)."""
    x = np.array(x0, float)
    m = x.shape[1]
    alpha, r0, d = (np.broadcast_to(np.asarray(v, float), (m,)) for v in (alpha, r0, d))
    cols = [*_fixed_terms(alpha, side, A, Bc, r0, d), *(np.broadcast_to(np.asarray(v, float), (m,)) for v in (r3, L))]
    active = np.arange(m)
    done = np.zeros(m, bool)
    arm = np.full(m, np.nan)
    for _ in range(iters):
        if active.size == 0:
            break
        if active.size == m:  # every column: no copies
            px, py, h0, q3, qL = cols
            xa, Aa, Ba = x, A, Bc
        else:
            px, py, h0, q3, qL = (c[active] for c in cols)
            xa, Aa, Ba = x[:, active], A[:, active], Bc[:, active]
        F, J, w = _closure_at(xa, (px, py, h0), Aa, Ba, q3, qL)
        with np.errstate(invalid="ignore", divide="ignore"):
            step = _newton_step(F, J)
        ok = np.all(np.isfinite(step), axis=0)
        step[:, ~ok] = 0.0
        x[:, active] = xa - step
        # the lever arm at the new iterate, to first order (J's first column is dh_e, dh_c):
        # off by O(step^2)
        arm[active] = w + (J[0] + J[2]) * step[0] - J[0] * step[1] - J[2] * step[2]
        fine = ok & (np.max(np.abs(step), axis=0) < tol)
        done[active[fine]] = True
        active = active[ok & ~fine]
    return x, done, arm


# Newton's step that ends a build's solve: the iterate after a step s is off by
# about C s^2 (quadratic convergence; C of order one here), so 1e-5 leaves
# about 1e-10 rad. At 1e-5 a build takes 2.3 closure evaluations a crank angle
# instead of 3.1 at 1e-9 (the cam Monte Carlo about a fifth faster); its
# builds' peaks and strokes moved by at most 6e-7 um and 6e-7 deg (ye2023's
# and nano-hummingbird's cams, 4 000 builds each).
BUILD_TOL = 1e-5


@dataclass
class CamBuilds:
    """The forward simulator's figures of n cam builds (NaN where a loop does not close)."""

    stroke_left: np.ndarray  # [rad]
    stroke_right: np.ndarray
    peak: np.ndarray  # peak stuck/slack [mm]
    closes: np.ndarray  # bool
    peak_sweep: np.ndarray | None = None  # (m, n): the peak under each row of a sweep's phase errors [mm]


def simulate_cam_builds(left: tuple, right: tuple, r0, r3, points: int = 360, phase: float | None = None,
                        chunk: int = 18_000, phase_error: np.ndarray | None = None,
                        sweep: np.ndarray | None = None) -> CamBuilds:
    """simulate_cam's figures for n builds, vectorised over builds x crank
    angles. left, right: (A, B, d, L) of each side, A and B (K+1, n) the
    profiles' support coefficients (b[0] = 0), d and L (n,); r0, r3 (n,): the
    bearing. ``phase``: the pair sum S0 a fixed assembly holds (the nominal
    build's CamKinematics.phase; None: each build's best); ``phase_error``
    (n,): each build's error of it [rad] (model.assembly.centres); ``sweep``
    (m, n): other phase errors of the same builds, whose peaks go to peak_sweep."""
    alpha = crank_grid(points)
    n = left[0].shape[1]
    r0, r3 = np.broadcast_to(np.asarray(r0, float), (n,)), np.broadcast_to(np.asarray(r3, float), (n,))
    out = CamBuilds(*(np.full(n, np.nan) for _ in range(3)), np.zeros(n, bool))
    if sweep is not None:
        out.peak_sweep = np.full(np.shape(sweep), np.nan)
    per = max(1, chunk // points)
    start = {}  # every build starts from the mean build's taut angles (a few Newton steps away)
    for side, (A, Bc, d, L) in (("left", left), ("right", right)):
        mean = [np.full((1, points), v) for v in (np.mean(r0), np.mean(r3), np.mean(d), np.mean(L))]
        Am, Bm = np.repeat(A.mean(axis=1, keepdims=True), points, 1), np.repeat(Bc.mean(axis=1, keepdims=True), points, 1)
        x0 = circle_start(alpha, side, Am[0], mean[0][0], mean[1][0], mean[2][0], mean[3][0])
        for frac in (0.25, 0.5, 0.75, 1.0):  # homotopy from the circle of the mean radius
            At = Am.copy()
            At[1:], Bt = frac * Am[1:], frac * Bm
            x0, conv, _ = solve_taut_batch(side, At, Bt, alpha, *(v[0] for v in mean), x0)
        if not conv.all():
            raise NumericalError("the cam's string loop does not close at every crank angle of the mean build")
        start[side] = x0
    for s0 in range(0, n, per):
        j = np.arange(s0, min(n, s0 + per))
        rep = lambda v, j=j: np.repeat(np.asarray(v)[..., j], points, axis=-1)  # noqa: E731
        al = np.tile(alpha, j.size)
        th, w, ok = {}, {}, np.ones(j.size, bool)
        for side, (A, Bc, d, L) in (("left", left), ("right", right)):
            Ar, Br, dr, Lr, q0, q3 = rep(A), rep(Bc), rep(d), rep(L), rep(r0), rep(r3)
            x0 = np.tile(start[side], j.size)
            x, conv, arm = solve_taut_batch(side, Ar, Br, al, q0, q3, dr, Lr, x0, tol=BUILD_TOL)
            ok &= conv.reshape(j.size, points).all(axis=1)
            th[side] = x[0].reshape(j.size, points)
            w[side] = arm.reshape(j.size, points)
        th_l, th_r = th["left"], th["right"]
        mid = 0.5 * (th_l.max(axis=1) + th_l.min(axis=1))
        raw = -(th_l - mid[:, None]) - th_r
        ww = 0.5 * (w["left"] + w["right"])
        best = best_offsets(raw, ww) if phase is None else None

        def peak_at(err, j=j, best=best, mid=mid, raw=raw, ww=ww):  # mismatch = S0 - S: offset c = mid - S0
            c = best
            if phase is not None or err is not None:
                S0 = assembly.centres("adjusted" if phase is None else "fixed", None if best is None else mid - best,
                                      phase, 0.0 if err is None else err[j])
                c = mid - S0
            return np.max(np.abs(ww * (raw - c[:, None])), axis=1)

        peak = peak_at(phase_error)
        for row, err in enumerate([] if sweep is None else sweep):
            out.peak_sweep[row, j] = np.where(ok, peak_at(err), np.nan)
        sl = parabolic_extremes(th_l, np.argmax) + parabolic_extremes(-th_l, np.argmax)
        sr = parabolic_extremes(th_r, np.argmax) + parabolic_extremes(-th_r, np.argmax)
        for name, v in (("stroke_left", sl), ("stroke_right", sr), ("peak", peak)):
            getattr(out, name)[j] = np.where(ok, v, np.nan)
        out.closes[j] = ok
    return out
