"""The cam NLP's rows, stated once for the cam stage (cam.transcription) and
the co-design (codesign.nlp): closure at every node, the profile's shape
(curvature, envelope, wrap, axle), the stroke window and the epigraph of the
peak stuck/slack. Each stage makes its own unknowns (the co-design's geometry
is unknown too, the cam's a parameter) and its objective, and calls these in
its own order; a bound may be a number, a parameter or an expression of the
unknowns (Opti.constrain moves the latter into the row).
"""

from functools import cache

import casadi as ca
import numpy as np

from ..solvers import Opti
from .closure import node_function

CLOSURE_SCALE = 0.01  # of the closure rows, for IPOPT
EPIGRAPH_SCALE = 10.0  # of the epigraph rows


def pair_error(theta_k, theta_h, arm_k, arm_h, offset):
    """Stuck/slack of the pair (k, k + N/2) [um]: the string length the pair sum
    S = theta(a) + theta(a - pi) moves off ``offset``, at the pair's mean arm."""
    return 1e3 * (0.5 * (arm_k + arm_h)) * ((theta_k + theta_h) - offset)


@cache
def pair_rows(order: int) -> ca.Function:
    """One node pair's rows, as the NLP's (scaled): (u = [x_k, x_{k+N/2}, c,
    geometry, offset, z], q = [alpha_k, alpha_{k+N/2}]) -> [closure at k,
    closure at k + N/2, epigraph hi, epigraph lo]."""
    u, q = ca.SX.sym("u", 2 * order + 13), ca.SX.sym("q", 2)
    xk, xh, c, geometry, offset, z = ca.vertsplit(u, [0, 3, 6, 2 * order + 7, 2 * order + 11, 2 * order + 12,
                                                      2 * order + 13])
    node = node_function("left", order)
    (Fk, ak), (Fh, ah) = node(xk, q[0], c, geometry), node(xh, q[1], c, geometry)
    err = pair_error(xk[0], xh[0], ak, ah, offset)
    return ca.Function("pair_rows", [u, q], [ca.vertcat(Fk / CLOSURE_SCALE, Fh / CLOSURE_SCALE,
                                                         (z - err) / EPIGRAPH_SCALE, (z + err) / EPIGRAPH_SCALE)])


@cache
def node_rows(order: int) -> ca.Function:
    """One node's closure rows, as the NLP's: (u = [x_k, c, geometry], q = [alpha_k]) -> closure at k."""
    u, q = ca.SX.sym("u", 2 * order + 8), ca.SX.sym("q")
    xk, c, geometry = ca.vertsplit(u, [0, 3, 2 * order + 4, 2 * order + 8])
    return ca.Function("node_rows", [u, q], [node_function("left", order)(xk, q, c, geometry)[0] / CLOSURE_SCALE])


def basis(order: int, phi, derivative: int = 0) -> np.ndarray:
    """Rows: the linear map from coeffs [a0..aK, b1..bK] to h^(derivative)(phi)."""
    k = np.arange(1, order + 1)
    kp = np.outer(phi, k)
    dcos = [np.cos, lambda t: -np.sin(t), lambda t: -np.cos(t)][derivative]
    dsin = [np.sin, np.cos, lambda t: -np.sin(t)][derivative]
    scale = k.astype(float) ** derivative
    const = np.ones((phi.size, 1)) if derivative == 0 else np.zeros((phi.size, 1))
    return np.hstack([const, dcos(kp) * scale, dsin(kp) * scale])


def vertex(theta, k):
    """Extreme of the parabola through nodes k - 1, k, k + 1 of a periodic row."""
    n = theta.numel() if hasattr(theta, "numel") else len(theta)
    ym, y0, yp = theta[(k - 1) % n], theta[k], theta[(k + 1) % n]
    return y0 - (ym - yp) ** 2 / (8 * (ym - 2 * y0 + yp))


def wraps(X):
    """Each strand's wrap from its anchor E (normal angle 0) to its contact,
    at every node [rad]: -(psi - theta), E's arc H(0) - H(psi - theta) over r1."""
    return ca.horzcat(X[0, :] - X[1, :], X[0, :] - X[2, :])


def hold_wrap_and_axle(opti: Opti, X, h, max_wrap, axle_min) -> None:
    """The named constraints a wound cam on its axle must meet (issue 26):
    every strand wound (wrap >= 0) and at most max_wrap on its roller (no
    stacking), and the profile's least distance from the axis (its least h)
    at least ``axle_min``; numbers or CasADi parameters alike."""
    opti.constrain("wrap", wraps(X).T, lower=0.0, upper=max_wrap, scale=1.0)
    opti.constrain("axle_clearance", h, lower=axle_min, scale=0.1)


class CamRows:
    """The rows on coefficients ``c`` (2K + 1) and nodes ``X`` (3 x N, the left
    roller's [theta; psi_e; psi_c]; the right roller is node k + N/2)."""

    def __init__(self, opti: Opti, c, X, K: int):
        self.opti, self.c, self.X, self.K, self.N = opti, c, X, K, X.shape[1]
        self.theta = X[0, :]
        self.arm = None  # the lever arm at the nodes: set by closure

    def closure(self, alpha, geometry) -> None:
        """Both tangencies and the string length at every node (alpha: 1 x N,
        geometry: [r0, r3, d, L])."""
        self.alpha, self.geometry, self.closure_at = alpha, geometry, self.opti.rows
        F, self.arm = self.F = node_function("left", self.K).map(self.N)(self.X, alpha, self.c, geometry)
        self.opti.constrain("closure", ca.vec(F), lower=0.0, upper=0.0, scale=CLOSURE_SCALE)

    def profile(self, phi, min_curvature_radius, inner, outer_squared, max_wrap, axle_min):
        """Convex with the smallest radius of curvature, h at least ``inner`` and
        h^2 + h'^2 at most ``outer_squared`` at the normal angles ``phi``; the
        strands' wrap and the axle's clearance. Returns h at ``phi``."""
        K, c, opti = self.K, self.c, self.opti
        H0, H1, H2 = basis(K, phi), basis(K, phi, 1), basis(K, phi, 2)
        opti.constrain("radius_of_curvature", ca.mtimes(H0 + H2, c), lower=min_curvature_radius, scale=0.1)
        h, dh = ca.mtimes(H0, c), ca.mtimes(H1, c)
        opti.constrain("envelope_inner", h, lower=inner, scale=0.1)
        opti.constrain("envelope_outer", h**2 + dh**2, upper=outer_squared, scale=0.1)
        hold_wrap_and_axle(opti, self.X, h, max_wrap, axle_min)
        return h

    def stroke(self, top: int, bottom: int):
        """The stroke at the vertices of the parabolas through the turning nodes
        and their neighbours (as the forward simulator refines its extremes)."""
        return vertex(self.theta, top) - vertex(self.theta, bottom)

    def stroke_window(self, lo, hi) -> None:
        """Every node's theta within [lo, hi]."""
        self.opti.constrain("stroke_window_lo", (self.theta - lo).T, lower=0.0, scale=0.1)
        self.opti.constrain("stroke_window_hi", (hi - self.theta).T, lower=0.0, scale=0.1)

    def pair_error(self, offset):
        """Stuck/slack of each pair (k, k + N/2) [um] (pair_error)."""
        h = self.N // 2
        return pair_error(self.theta[:h], self.theta[h:], self.arm[:h], self.arm[h:], offset)

    def epigraph(self, z, err) -> None:
        """z at least |err| everywhere."""
        self.epigraph_at = self.opti.rows
        self.opti.constrain("peak_epigraph_hi", (z - err).T, lower=0.0, scale=EPIGRAPH_SCALE)
        self.opti.constrain("peak_epigraph_lo", (z + err).T, lower=0.0, scale=EPIGRAPH_SCALE)

    def by_pairs(self, offset, z) -> None:
        """Derivatives by node pair (Opti.block): the closure at both nodes and the
        pair's epigraph rows (made by pair_error), on the pair's own unknowns."""
        h, K = self.N // 2, self.K
        k = np.arange(h)
        U = ca.vertcat(self.X[:, :h], self.X[:, h:], ca.repmat(ca.vertcat(self.c, self.geometry, offset, z), 1, h))
        Q = ca.vertcat(self.alpha[:, :h], self.alpha[:, h:])
        node = self.closure_at + 3 * k + np.arange(3)[:, None]
        at = np.vstack([node, node + 3 * h, self.epigraph_at + k, self.epigraph_at + h + k])
        self.opti.block(pair_rows(K), U, Q, at, self.F)

    def by_nodes(self) -> None:
        """Derivatives by node (Opti.block): the closure rows, on the node's own unknowns."""
        N, K = self.N, self.K
        U = ca.vertcat(self.X, ca.repmat(ca.vertcat(self.c, self.geometry), 1, N))
        at = self.closure_at + 3 * np.arange(N) + np.arange(3)[:, None]
        self.opti.block(node_rows(K), U, self.alpha, at, self.F)

    def smoothness(self):
        """sum (k/K)^4 (a_k^2 + b_k^2)."""
        k = np.arange(1, self.K + 1) ** 2 / self.K**2
        return ca.sumsqr(np.concatenate([k, k]) * self.c[1:])
