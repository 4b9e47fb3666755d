"""Convex smoothing of a sampled profile, and the convexity certificate.

A profile is polar samples rho[i] at psi[i] = 2 pi i / M about the roller
axis. With u = 1/rho, the closed polygon through the samples is convex
exactly when u[i-1] + u[i+1] - 2 cos(dpsi) u[i] >= 0 at every i: a linear
condition, so the nearest convex profile is a QP (cvxpy with Clarabel). The
minimum radius of curvature is held by the same expression, bounded above
with its nonlinear right-hand side frozen at the previous iterate; a few
re-solves make the exact discrete test pass.

The smoothed polygon then goes on Fourier harmonics (a support function).
A plain truncated series (fit_support) is not convex here: the QP leaves
nearly straight stretches, deltas of h + h'' that Gibbs ripples turn
negative. fit_support_convex is the least-squares fit with h + h'' >= the
minimum radius of curvature held at every sample: a second, small QP.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import NumericalError
from ..geometry.support import FourierSupport, support_of_points


def polar_to_xy(rho):
    psi = 2 * np.pi * np.arange(rho.size) / rho.size
    return rho * np.cos(psi), rho * np.sin(psi)


def turning(u, dpsi):
    """Discrete (u + u'') dpsi^2: >= 0 iff the polygon turns left there."""
    return np.roll(u, 1) + np.roll(u, -1) - 2 * np.cos(dpsi) * u


def circumradii(x, y):
    """Radius of the circle through each vertex and its two neighbours."""
    ax, ay = np.roll(x, 1) - x, np.roll(y, 1) - y
    bx, by = np.roll(x, -1) - x, np.roll(y, -1) - y
    cross = ax * by - ay * bx
    a, b = np.hypot(ax, ay), np.hypot(bx, by)
    c = np.hypot(ax - bx, ay - by)
    with np.errstate(divide="ignore"):
        return np.where(np.abs(cross) > 0, a * b * c / (2 * np.abs(cross)), np.inf)


@dataclass(frozen=True)
class Certificate:
    convex: bool  # every turn of the closed polygon is to the left
    min_radius_of_curvature: float  # smallest circumradius of three neighbours [mm]
    meets_min_radius: bool

    def as_dict(self) -> dict:
        return {"convex": self.convex, "min_radius_of_curvature_mm": self.min_radius_of_curvature,
                "meets_min_radius": self.meets_min_radius}


def certify(x, y, min_radius_of_curvature: float = 0.0) -> Certificate:
    """Convexity and curvature of a closed counter-clockwise polyline."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ax, ay = x - np.roll(x, 1), y - np.roll(y, 1)
    bx, by = np.roll(x, -1) - x, np.roll(y, -1) - y
    left = ax * by - ay * bx > 0
    rmin = float(np.min(circumradii(x, y)))
    return Certificate(bool(np.all(left)), rmin, rmin >= min_radius_of_curvature * (1 - 1e-9))


def smooth_convex(rho, min_radius_of_curvature: float = 0.0, eps: float = 1e-4, iters: int = 8):
    """Nearest (in rho, to first order) convex profile with the minimum radius.

    ``eps`` [1/mm] keeps u + u'' a little above zero: strictly convex, beyond
    the QP solver's tolerance."""
    import cvxpy as cp  # heavy (1-2 s): imported where used, so the CLI starts fast
    rho = np.asarray(rho, float)
    M = rho.size
    dpsi = 2 * np.pi / M
    u0 = 1.0 / rho
    u = cp.Variable(M)
    D = np.roll(np.eye(M), 1, axis=1) + np.roll(np.eye(M), -1, axis=1) - 2 * np.cos(dpsi) * np.eye(M)
    w = rho**2  # d rho = -rho^2 d u
    ref = u0
    out = u0
    for _ in range(iters):
        cons = [D @ u >= eps * dpsi**2]
        if min_radius_of_curvature > 0:
            du = (np.roll(ref, -1) - np.roll(ref, 1)) / (2 * dpsi)
            cap = (ref**2 + du**2) ** 1.5 / (ref**3 * min_radius_of_curvature) * dpsi**2
            cons.append(D @ u <= cap)
        prob = cp.Problem(cp.Minimize(cp.sum_squares(cp.multiply(w, u - u0))), cons)
        prob.solve(solver=cp.CLARABEL)
        if prob.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
            raise NumericalError(f"no convex profile near the samples (QP {prob.status})")
        out = np.asarray(u.value, float)
        cert = certify(*polar_to_xy(1.0 / out), min_radius_of_curvature)
        if cert.convex and cert.meets_min_radius:
            break
        ref = out
    return 1.0 / out


def fit_support_convex(x, y, order: int, min_radius_of_curvature: float = 0.0,
                       samples: int = 4096) -> FourierSupport:
    """Fourier support function of order ``order`` nearest (least squares at
    ``samples`` normal angles) to the polyline's own, with radius of curvature
    h + h'' >= ``min_radius_of_curvature`` at those angles. Unconstrained, it
    is fit_support (the same projection); a denser check between the samples
    raises ValueError if the bound does not hold there."""
    import cvxpy as cp  # heavy (1-2 s): imported where used, so the CLI starts fast
    phi = np.linspace(0, 2 * np.pi, samples, endpoint=False)
    k = np.arange(order + 1)
    C, S = np.cos(np.outer(phi, k)), np.sin(np.outer(phi, k[1:]))
    A = np.hstack([C, S])
    R = np.hstack([C * (1 - k**2), S * (1 - k[1:] ** 2)])  # h + h''
    c = cp.Variable(2 * order + 1)
    h = support_of_points(np.asarray(x, float), np.asarray(y, float), phi)
    # |A c - h|^2 / samples as its normal equations' quadratic (2K+1 square, not
    # 4096 residuals for the solver): the same minimiser, a sixth of the time
    G, q = A.T @ A / samples, A.T @ h / samples
    prob = cp.Problem(cp.Minimize(cp.quad_form(c, cp.psd_wrap(G)) - 2 * q @ c),
                      [R @ c >= min_radius_of_curvature * (1 + 1e-3)])  # 0.1% for between the samples
    prob.solve(solver=cp.CLARABEL)
    if prob.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
        raise ValueError(f"no convex Fourier fit of order {order} (QP {prob.status})")
    v = np.asarray(c.value, float)
    fit = FourierSupport(v[: order + 1], np.concatenate([[0.0], v[order + 1 :]]))
    dense = np.linspace(0, 2 * np.pi, 8 * samples, endpoint=False)
    worst = float(np.min(fit.radius_of_curvature(dense)))
    if worst < min_radius_of_curvature * (1 - 1e-6):
        raise ValueError(f"convex Fourier fit: radius of curvature {worst:.4g} mm between samples "
                         f"< {min_radius_of_curvature:g} mm")
    return fit
