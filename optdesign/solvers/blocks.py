"""Derivatives of an NLP whose rows are mostly copies of one block (a cam's
node pairs: each pair's rows see its own nodes and the few shared unknowns).

One block's Jacobian and Lagrangian Hessian are taken on its own unknowns u
(SX, a few dozen instructions' worth), mapped over the blocks and scattered
into the NLP's by u's Jacobian Ju (constant: u is affine in the unknowns):
J = D Ju, H = Ju' B Ju, D and B block diagonal. The other rows are
differentiated on their own expressions, the blocks' cut out of the graph.
On a 360-node cam this replaces one 1.1 M-instruction Hessian of the whole
Lagrangian (3-4 s to build per shape) by the block's. The rest is
differentiated as MX and made SX, or (Opti.rest_sx) made SX first and
differentiated there.
"""

import casadi as ca
import numpy as np


def selection(n_rows: int, rows) -> ca.DM:
    """The n_rows x len(rows) matrix putting row i of its right factor at rows[i]."""
    rows = [int(r) for r in rows]
    return ca.DM(ca.Sparsity.triplet(n_rows, len(rows), rows, list(range(len(rows)))), 1.0)


def block_jacobian(b, x):
    """One declaration's (rows of g, block-major; their Jacobian in x; u's Jacobian Ju)."""
    m, n_blocks = b.U.shape
    u, q = ca.SX.sym("u", m), ca.SX.sym("q", b.Q.shape[0])
    jac = ca.Function("block_jac", [u, q], [ca.jacobian(b.rows(u, q), u)]).map(n_blocks)
    Ju = ca.jacobian(ca.vec(b.U), x)
    if ca.depends_on(Ju, x):
        raise ValueError("a block's unknowns must be affine in the NLP's")
    D = ca.diagcat(*ca.horzsplit(jac(b.U, b.Q), m))
    return b.at.T.ravel(), ca.mtimes(D, Ju), Ju  # block-major, as vec(U) and the mapped outputs


def block_parts(b, x, lam):
    """One declaration's (rows of g, their Jacobian, its Hessian term)."""
    m, n_blocks = b.U.shape
    at, J, Ju = block_jacobian(b, x)
    u, q, lb = ca.SX.sym("u", m), ca.SX.sym("q", b.Q.shape[0]), ca.SX.sym("lam", b.at.shape[0])
    hess = ca.Function("block_hess", [u, q, lb], [ca.hessian(ca.dot(lb, b.rows(u, q)), u)[0]]).map(n_blocks)
    lam_b = ca.reshape(lam[at.tolist()], b.at.shape[0], n_blocks)
    B = ca.diagcat(*ca.horzsplit(hess(b.U, b.Q, lam_b), m))
    return at, J, ca.mtimes([Ju.T, B, Ju])


def blocked_derivatives(opti) -> dict:
    """nlpsol's grad_f, jac_g and hess_lag for an Opti with blocks (Opti.block)."""
    x, p, f, g = opti.x, opti.p, opti.f, opti.g
    n_g = g.numel()
    assert opti.rows == n_g, "rows of g miscounted"
    sigma, lam = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", n_g)
    in_block = np.zeros(n_g, dtype=bool)
    cut, J, H = [], 0, 0
    for b in opti.blocks:
        at, Jb, Hb = block_parts(b, x, lam)
        in_block[at] = True
        cut += b.cut
        J += ca.mtimes(selection(n_g, at), Jb)
        H += Hb
    rest = np.flatnonzero(~in_block)
    stand_ins = [ca.MX.sym("cut", e.sparsity()) for e in cut]
    g_rest, f_rest = ca.graph_substitute([g[rest.tolist()], f], cut, stand_ins)
    if any(ca.depends_on(ca.vertcat(g_rest, f_rest), s) for s in stand_ins):
        raise ValueError("a cut expression is used by rows outside the blocks")
    zeros = [ca.DM.zeros(e.sparsity()) for e in cut]  # the stand-ins are still in the graph, with no effect
    if opti.rest_sx:
        jac_rest, hess_rest, grad_f = _sx_rest(x, p, stand_ins, g_rest, f_rest)
    else:
        lam_rest = ca.MX.sym("lam_rest", rest.size)
        jac_rest = ca.Function("rest_jac", [x, p, *stand_ins], [ca.jacobian(g_rest, x)]).expand()
        hess_rest = ca.Function("rest_hess", [x, p, sigma, lam_rest, *stand_ins],
                                [ca.hessian(sigma * f_rest + ca.dot(lam_rest, g_rest), x)[0]]).expand()
        grad_f = ca.Function("grad_f", [x, p, *stand_ins], [f_rest, ca.gradient(f_rest, x)]).expand()
    g_fun = ca.Function("nlp_g", [x, p], [g]).expand()
    J += ca.mtimes(selection(n_g, rest), jac_rest(x, p, *zeros))
    H += hess_rest(x, p, sigma, lam[rest.tolist()], *zeros)
    return {
        "grad_f": ca.Function("nlp_grad_f", [x, p], grad_f(x, p, *zeros)),
        "jac_g": ca.Function("nlp_jac_g", [x, p], [g_fun(x, p), J]),
        "hess_lag": ca.Function("nlp_hess_l", [x, p, sigma, lam], [ca.triu(H)]),
    }


def _sx_rest(x, p, stand_ins, g_rest, f_rest):
    """The rest's Jacobian, Hessian and gradient taken on its expanded (SX)
    graph, where what it reads of the blocks' Functions but does not depend on
    folds away (Opti.rest_sx)."""
    rest = ca.Function("rest", [x, p, *stand_ins], [g_rest, f_rest]).expand()
    xs, ps = ca.SX.sym("x", x.sparsity()), ca.SX.sym("p", p.sparsity())
    ss = [ca.SX.sym("cut", e.sparsity()) for e in stand_ins]
    gs, fs = rest(xs, ps, *ss)
    sig, lam = ca.SX.sym("lam_f"), ca.SX.sym("lam_rest", gs.numel())
    return (ca.Function("rest_jac", [xs, ps, *ss], [ca.jacobian(gs, xs)]),
            ca.Function("rest_hess", [xs, ps, sig, lam, *ss], [ca.hessian(sig * fs + ca.dot(lam, gs), xs)[0]]),
            ca.Function("grad_f", [xs, ps, *ss], [fs, ca.gradient(fs, xs)]))
