"""Both rollers over a crank revolution: flapping angles, stroke, stuck/slack.

Conventions (model notes, section 3):
- flap_left = -(theta_left - theta_left0), flap_right = theta_right - theta_right0;
- theta_left0 is the left roller's mid-stroke angle;
- theta_right0 is the best assembly: it centres the mismatch, so the peak
  stuck/slack is as small as the string lengths can make it;
- mismatch = flap_left - flap_right of the two taut angles;
- stuck_slack = 2 r1 (flap_left - flap_right): string length the phase-keeper
  coupling is short of (> 0, stuck: strings stretched) or has to spare
  (< 0, slack: play in the wing). Why this sign: a loop held at a roller angle
  theta needs the length L + 2 r1 (theta - theta_taut) (model notes, section 7:
  each radian pays out r1 on each strand, and E sits further counter-clockwise
  the longer the string). When flap_left > flap_right, the common flapping
  angle lies between the two taut ones, which turns BOTH rollers past their
  taut angles: both loops are stretched, by r1 * mismatch each at the best
  split, 2 r1 * mismatch in all.
"""

from dataclasses import dataclass

import numpy as np

from .closure import drive_loop
from .dimensions import Design, check_valid_stroke
from .symbolic import pair_sum_function, pair_sum_parts_function, theta_function

# Crank angles of the simulation that judges a design (the search's optima, the
# constraint tables, the yield's nominal figures); the extremes are Newton-refined,
# so it sets their starting grid, not their precision.
JUDGE_POINTS = 720
DEFAULT_SIMULATE_POINTS = 3600  # crank angles of simulate's default turn (the simulate command's)


def crank_grid(points: int) -> np.ndarray:
    if points < 8:
        raise ValueError(f"points must be >= 8, got {points}")
    return np.linspace(0.0, 2.0 * np.pi, points, endpoint=False)


def midrange(x: np.ndarray) -> float:
    return 0.5 * (float(np.max(x)) + float(np.min(x)))


def newton_stationary(fn, alpha0, p, iters: int = 12):
    """Newton on df/dalpha = 0 from alpha0 (scalar or array); fn gives (f, df, d2f)."""
    a = np.array(alpha0, dtype=float)
    mapped = fn if a.ndim == 0 else fn.map(a.size)
    for _ in range(iters):
        _, d1, d2 = mapped(a.reshape(1, -1) if a.ndim else a, p)
        step = (np.asarray(d1) / np.asarray(d2)).reshape(a.shape)
        a = a - step
        if np.max(np.abs(step)) < 1e-15:
            break
    return a


@dataclass(frozen=True)
class Turning:
    alpha_max: float  # crank angle of the largest theta [rad, in [0, 2pi)]
    alpha_min: float
    stroke: float  # theta(alpha_max) - theta(alpha_min) [rad]


def turning_points(side: str, design: Design, alpha: np.ndarray, theta: np.ndarray) -> Turning:
    fn = theta_function(side)
    p = design.as_vector()
    a_max = float(newton_stationary(fn, alpha[int(np.argmax(theta))], p))
    a_min = float(newton_stationary(fn, alpha[int(np.argmin(theta))], p))
    stroke = float(fn(a_max, p)[0]) - float(fn(a_min, p)[0])
    two_pi = 2.0 * np.pi
    return Turning(a_max % two_pi, a_min % two_pi, stroke)


@dataclass(frozen=True)
class Kinematics:
    design: Design
    alpha: np.ndarray  # crank angle [rad]
    theta_left: np.ndarray  # taut angle of E, left roller [rad]
    theta_right: np.ndarray
    flap_left: np.ndarray  # [rad]
    flap_right: np.ndarray
    mismatch: np.ndarray  # flap_left - flap_right [rad], centred
    stuck_slack: np.ndarray  # [mm], > 0 stuck, < 0 slack
    left: Turning
    right: Turning
    pair_sum_extremes: tuple  # crank angles of the largest and smallest S [rad]
    stuck_slack_peak: float  # from the refined extremes of S [mm]

    @property
    def stroke_left(self) -> float:
        return self.left.stroke

    @property
    def stroke_right(self) -> float:
        return self.right.stroke

    def summary(self) -> dict:
        deg = np.degrees
        return {
            "design": self.design.as_dict(),
            "points": int(self.alpha.size),
            "stroke_left_deg": float(deg(self.stroke_left)),
            "stroke_right_deg": float(deg(self.stroke_right)),
            "extreme_crank_deg": sorted(
                float(deg(a)) for a in (self.left.alpha_max, self.left.alpha_min)
            ),
            "left_theta_max_crank_deg": float(deg(self.left.alpha_max)),
            "left_theta_min_crank_deg": float(deg(self.left.alpha_min)),
            "mismatch_ptp_deg": float(deg(np.ptp(self.mismatch))),
            "stuck_slack_peak_um": 1e3 * self.stuck_slack_peak,
            "stuck_slack_convention": "> 0 stuck (strings short), < 0 slack",
        }


def simulate(design: Design, points: int = DEFAULT_SIMULATE_POINTS, right: Design | None = None) -> Kinematics:
    """Both rollers over a turn. ``right``: the right roller's own part
    (its r1, d, L; the bearing's r0, r3 are ``design``'s, one part for both):
    the asymmetric closure of model notes section 8. None: twins."""
    alpha = crank_grid(points)
    params = design.as_dict()
    twins = right is None or right == design
    rparams = params if twins else {**right.as_dict(), "r0": design.r0, "r3": design.r3}
    th_l = drive_loop(alpha, "left", **params).theta
    th_r = drive_loop(alpha, "right", **rparams).theta
    if twins:
        s_hi, s_lo, a_hi, a_lo = pair_sum_extremes(design, alpha, th_l + th_r - np.pi)
        arm = design.r1
    else:
        s_hi, s_lo, a_hi, a_lo = pair_sum_extremes(design, alpha, th_l + th_r - np.pi, Design(**rparams))
        arm = 0.5 * (design.r1 + rparams["r1"])
    th_l0 = midrange(th_l)
    th_r0 = 0.5 * (s_hi + s_lo) + np.pi - th_l0  # best assembly: centred mismatch
    flap_l = -(th_l - th_l0)
    flap_r = th_r - th_r0
    mismatch = flap_l - flap_r
    rdesign = design if twins else Design(**rparams)
    left, right = turning_points("left", design, alpha, th_l), turning_points("right", rdesign, alpha, th_r)
    check_valid_stroke(design, max(left.stroke, right.stroke))
    return Kinematics(
        design=design,
        alpha=alpha,
        theta_left=th_l,
        theta_right=th_r,
        flap_left=flap_l,
        flap_right=flap_r,
        mismatch=mismatch,
        stuck_slack=2.0 * arm * mismatch,
        left=left,
        right=right,
        pair_sum_extremes=(a_hi, a_lo),
        stuck_slack_peak=arm * (s_hi - s_lo),
    )


def pair_sum_extremes(design: Design, alpha: np.ndarray, pair_sum: np.ndarray, right: Design | None = None):
    """Refined max and min of S = theta_L(a) + theta_L(a - pi): pi-periodic for
    twins; with a ``right`` part of its own, 2 pi-periodic (theta_L(a - pi; right))."""
    p = design.as_vector()
    if right is None:
        fn, period = pair_sum_function(), np.pi
    else:
        two = pair_sum_parts_function()
        fn, period = (lambda a, _p: two(a, p, right.as_vector())), 2.0 * np.pi
        fn.map = lambda n: (lambda a, _p: two.map(n)(a, p, right.as_vector()))
    a_hi = float(newton_stationary(fn, alpha[int(np.argmax(pair_sum))], p))
    a_lo = float(newton_stationary(fn, alpha[int(np.argmin(pair_sum))], p))
    return float(fn(a_hi, p)[0]), float(fn(a_lo, p)[0]), a_hi % period, a_lo % period
