"""The closure model over many designs at once (region plots, grid search).

``P`` is a (5, N) array whose columns are designs [r0, r1, r3, d, L]. Each
figure is the exact model's: grid extremes refined by Newton, as simulate does.
"""

from dataclasses import dataclass

import numpy as np

from .closure import drive_loop
from .kinematics import crank_grid, newton_stationary
from .symbolic import pair_sum_function, theta_function


def _extremes(fn, values, alpha, P):
    """Refined (max, min) of fn's output over alpha, per column of P."""
    out = []
    for pick in (np.argmax, np.argmin):
        a = newton_stationary(fn, alpha[pick(values, axis=0)], P)
        out.append(np.asarray(fn.map(a.size)(a.reshape(1, -1), P)[0]).ravel())
    return out


def strokes(P, points: int = 180) -> np.ndarray:
    """Left-roller stroke [rad] of every column of P."""
    P = np.asarray(P, dtype=float)
    alpha = crank_grid(points)
    theta = drive_loop(alpha[:, None], "left", *P[:, None, :]).theta
    hi, lo = _extremes(theta_function("left"), theta, alpha, P)
    return hi - lo


def stuck_slack_peaks(P, points: int = 180) -> np.ndarray:
    """Peak stuck/slack [mm] of every column of P, for the best assembly."""
    P = np.asarray(P, dtype=float)
    alpha = crank_grid(points)[: points // 2]  # S is pi-periodic
    theta = lambda a: drive_loop(a[:, None], "left", *P[:, None, :]).theta  # noqa: E731
    pair_sum = theta(alpha) + theta(alpha - np.pi)
    hi, lo = _extremes(pair_sum_function(), pair_sum, alpha, P)
    return P[1] * (hi - lo)


def _vertex(values, alpha, pick):
    """Crank angle of the largest (or smallest) value in each row of the
    periodic grid ``values`` (N, M): the grid extreme moved to the vertex of
    the parabola through it and its two neighbours. The value there is then
    taken from the exact model, so its error is second order in the vertex's
    (about 1e-10 rad at 720 points)."""
    n = values.shape[1]
    i = pick(values, axis=1)
    rows = np.arange(values.shape[0])
    ym, y0, yp = values[rows, i - 1], values[rows, i], values[rows, (i + 1) % n]
    curv = ym - 2.0 * y0 + yp
    with np.errstate(invalid="ignore", divide="ignore"):
        shift = np.where(curv != 0, 0.5 * (ym - yp) / curv, 0.0)
    return alpha[i] + np.clip(shift, -0.5, 0.5) * (alpha[1] - alpha[0])


def stroke_and_peak(P, points: int = 720):
    """Left stroke [rad] and peak stuck/slack [mm] of every column of P from
    ONE grid of theta over the turn (S(a) = theta(a) + theta(a - pi) is the
    grid shifted by half a turn); extremes by _vertex. Returns (stroke, peak)."""
    if points % 2:
        raise ValueError(f"points must be even, got {points}")
    P = np.asarray(P, dtype=float)
    cols = [x[:, None] for x in P]
    alpha = crank_grid(points)
    theta = drive_loop(alpha[None, :], "left", *cols).theta
    half = points // 2
    pair = theta[:, :half] + theta[:, half:]
    th = lambda a: drive_loop(a, "left", *P).theta  # noqa: E731
    S = lambda a: th(a) + th(a - np.pi)  # noqa: E731
    stroke = th(_vertex(theta, alpha, np.argmax)) - th(_vertex(theta, alpha, np.argmin))
    peak = P[1] * (S(_vertex(pair, alpha, np.argmax)) - S(_vertex(pair, alpha, np.argmin)))
    return stroke, peak


@dataclass
class PairFigures:
    """Per build: each wing's stroke [rad], the pair sum's refined extremes
    S_hi, S_lo [rad] and the mean lever arm [mm] (model notes, section 8)."""

    stroke_left: np.ndarray
    stroke_right: np.ndarray
    s_hi: np.ndarray
    s_lo: np.ndarray
    arm: np.ndarray

    def peak(self, centre=None) -> np.ndarray:
        """Peak stuck/slack [mm]. centre None: the best assembly per build (a
        tensioner re-centres the mismatch), arm (S_hi - S_lo); a centre: the
        assembly fixed at that S, 2 arm max(S_hi - c, c - S_lo)."""
        if centre is None:
            return self.arm * (self.s_hi - self.s_lo)
        return 2.0 * self.arm * np.maximum(self.s_hi - centre, centre - self.s_lo)


def pair_figures(PL, PR, points: int = 720) -> PairFigures:
    """Both wings of every build from ONE theta grid per side: the left roller
    from the columns of PL, the right from PR's (theta_R(a; pR) = theta_L(a - pi; pR)).
    S(a) = theta_L(a; pL) + theta_L(a - pi; pR) over the whole turn (with
    different parts it is not pi-periodic); extremes by _vertex, values exact.
    ``PR is PL`` (twin builds): the right grid is the left's."""
    if points % 2:
        raise ValueError(f"points must be even, got {points}")
    PL, PR = np.asarray(PL, dtype=float), np.asarray(PR, dtype=float)
    alpha = crank_grid(points)
    half = points // 2
    grid = lambda P: drive_loop(alpha[None, :], "left", *[x[:, None] for x in P]).theta  # noqa: E731
    th_l = grid(PL)
    th_r = th_l if PR is PL else grid(PR)  # twins (parts: shared): one grid
    pair = th_l + np.roll(th_r, half, axis=1)  # theta_R grid at a - pi
    th = lambda a, P: drive_loop(a, "left", *P).theta  # noqa: E731
    S = lambda a: th(a, PL) + th(a - np.pi, PR)  # noqa: E731
    stroke = lambda t, P: th(_vertex(t, alpha, np.argmax), P) - th(_vertex(t, alpha, np.argmin), P)  # noqa: E731
    return PairFigures(stroke(th_l, PL), stroke(th_r, PR), S(_vertex(pair, alpha, np.argmax)),
                       S(_vertex(pair, alpha, np.argmin)), 0.5 * (PL[1] + PR[1]))
