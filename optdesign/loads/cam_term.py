"""A cam roller's loads jet as a CasADi function of its Fourier coefficients
and geometry: what the co-design NLP writes the loaded stroke on (issue 23).

The loads stage's cam (rollers.CamRoller) fits its jet as Fourier series in
the crank angle from the forward simulator; the co-design shapes the cam, so
its jet is written on the closure's own unknowns instead. At a crank angle
alpha with the left roller taut at x = (theta, psi_e, psi_c) (the closure's
residuals F(x, alpha) = 0, cam/closure.node_function), the stretch's
expansion (rollers.Roller.stretch) needs the length residual with both
tangencies re-solved at a moved theta, l(theta, alpha): a = dl/dtheta,
b = d2l/dtheta2, and the alpha-derivatives of a, b, theta_taut and the pulls
along the taut curve (l = 0: theta_taut' = -l_alpha / a). The tangencies are
re-solved by two Newton steps from x: their error is O(D^4) in the move D,
so every derivative up to the third (b's alpha-derivative) is exact at x.
The right roller is the left one turned by pi at alpha + pi (point
symmetric: a twin profile, the bearing at -the left's offset): theta_R =
theta_L(alpha + pi) + pi, a and b the same, the pulls reversed."""

from functools import cache

import casadi as ca
import numpy as np

from ..cam.closure import node_function
from ..cam.rows import CLOSURE_SCALE
from ..cam.simulate import solve_taut
from ..model.kinematics import crank_grid
from .model import JET, PER_SIDE
from .rollers import pull_of

SIDE_ROWS = PER_SIDE  # theta_t, a, b, g_x, g_y, each with its alpha-derivative


@cache
def left_jet_function(order: int) -> ca.Function:
    """(x [3], alpha, c [2K + 1], [r0, r3, d, L]) -> the left roller's PER_SIDE
    jet rows at a taut x: [theta_t, ', a, ', b, ', g_x, ', g_y, ']."""
    x, a = ca.SX.sym("x", 3), ca.SX.sym("alpha")
    c, p = ca.SX.sym("c", 2 * order + 1), ca.SX.sym("p", 4)
    th, al, ps = ca.SX.sym("th"), ca.SX.sym("al"), ca.SX.sym("ps", 2)
    F = node_function("left", order)(ca.vertcat(th, ps), al, c, p)[0]
    G = ca.Function("G", [th, ps, al, c, p], [F[:2], ca.jacobian(F[:2], ps)])
    F3 = ca.Function("F3", [th, ps, al, c, p], [F[2]])
    psi = x[1:]
    for _ in range(2):  # Newton on the tangencies at fixed (th, al), from the taut x
        g, J = G(th, psi, al, c, p)
        psi = psi - ca.solve(J, g)
    ell = F3(th, psi, al, c, p)
    a_ = ca.jacobian(ell, th)
    b_ = ca.jacobian(a_, th)
    rows = [ca.jacobian(ell, al), a_, b_, ca.jacobian(a_, al), ca.jacobian(b_, al), ca.jacobian(b_, th),
            ca.jacobian(psi, th), ca.jacobian(psi, al)]
    at = ca.Function("at", [th, al, x[1:], c, p], rows)(x[0], a, x[1:], c, p)
    l_al, A, Bv, a_al, b_al, b_th, psi_th, psi_al = at
    dth = -l_al / A
    dpsi = psi_th * dth + psi_al
    pe, pc = x[1], x[2]
    gx, gy = pull_of(pe, pc)
    dgx = -ca.cos(pe) * dpsi[0] - ca.cos(pc) * dpsi[1]
    dgy = -ca.sin(pe) * dpsi[0] - ca.sin(pc) * dpsi[1]
    out = ca.vertcat(x[0], dth, A, a_al + Bv * dth, Bv, b_al + b_th * dth, gx, dgx, gy, dgy)
    assert out.shape[0] == SIDE_ROWS
    return ca.Function("cam_left_jet", [x, a, c, p], [out])


@cache
def jet_block_rows(order: int) -> ca.Function:
    """One crank angle's rows, as the co-design NLP's (Opti.block): (u = [x (3),
    jet (SIDE_ROWS), c, [r0, r3, d, L]], q = [alpha]) -> [closure / CLOSURE_SCALE,
    jet - left_jet_function]: the taut state and the jet as unknowns held by rows,
    so the jet's derivatives are taken once, on one angle's unknowns."""
    n = 3 + SIDE_ROWS + 2 * order + 1 + 4
    u, q = ca.SX.sym("u", n), ca.SX.sym("q")
    x, jet, c, p = ca.vertsplit(u, [0, 3, 3 + SIDE_ROWS, n - 4, n])
    F = node_function("left", order)(x, q, c, p)[0]
    return ca.Function("jet_rows", [u, q], [ca.vertcat(F / CLOSURE_SCALE, jet - left_jet_function(order)(x, q, c, p))])


def right_of(left):
    """The right roller's rows from the left's at alpha + pi (the module's docstring)."""
    sign = ca.DM([1, 1, 1, 1, 1, 1, -1, -1, -1, -1])
    return ca.vertcat(left[0, :] + np.pi, left[1:, :] * ca.repmat(sign[1:], 1, left.shape[1]))


def cam_jet_rows(left, theta0, r3):
    """JET rows at M crank angles from the left roller's SIDE_ROWS jet rows
    ``left`` there and at each + pi (SIDE_ROWS x 2M)."""
    M = left.shape[1] // 2
    rows = ca.vertcat(left[:, :M], right_of(left[:, M:]), ca.repmat(ca.vertcat(theta0[0], theta0[1], r3), 1, M))
    assert rows.shape[0] == JET
    return rows


def taut_start(profile, design, N: int):
    """The left roller's taut states at the N nodes and midpoints and at each + pi
    (forward simulator, numbers): the cam jets' unknowns' start, and their angles."""
    alpha = crank_grid(N)
    half = np.concatenate([alpha, alpha + np.pi / N])
    angles = np.concatenate([half, half + np.pi])
    return angles, solve_taut(profile, angles, "left", design.r0, design.r3, design.d, design.L)
