"""The closure model over many designs at once (region plots, grid search).

``P`` is a (5, N) array whose columns are designs [r0, r1, r3, d, L]. Each
figure is the exact model's: grid extremes refined by Newton, as simulate does.
"""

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
