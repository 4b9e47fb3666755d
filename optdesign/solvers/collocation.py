"""The collocation pieces every transcription here shares: compressed
Hermite-Simpson over a closed (periodic) grid, first-order jets in the crank
angle, and the stationary-extreme constraints that hold an unknown angle at a
maximum or minimum of a function."""

import casadi as ca


def hermite_simpson_periodic(f, X, args_k, args_m, h):
    """The gaps of compressed Hermite-Simpson on a closed grid (node N is node 0).

    ``f`` maps (X, *args) -> (dX, ...) over the N nodes at once (a mapped
    Function); ``args_k`` are its other inputs at the nodes and ``args_m`` at
    the midpoints. Returns (gap, outputs of f at the nodes), gap = X_{k+1} -
    X_k - h/6 (F_k + 4 F_m + F_{k+1}), unscaled; all gaps zero means the nodes
    lie on a periodic solution of dX/dt = f."""
    out_k = f(X, *args_k)
    Fk = _first(out_k)
    Xn, Fn = ca.horzcat(X[:, 1:], X[:, :1]), ca.horzcat(Fk[:, 1:], Fk[:, :1])
    return hermite_simpson_gap(f, X, Xn, Fk, Fn, args_m, h), out_k


def hermite_simpson_gap(f, Xk, Xn, Fk, Fn, args_m, h):
    """The gap of one interval (or of columns of them) from its end states and
    their slopes: Xn - Xk - h/6 (Fk + 4 F(Xm) + Fn), Xm the Hermite midpoint."""
    Xm = 0.5 * (Xk + Xn) + h / 8 * (Fk - Fn)
    Fm = _first(f(Xm, *args_m))
    return Xn - Xk - h / 6 * (Fk + 4 * Fm + Fn)


def _first(out):
    return out[0] if isinstance(out, (list, tuple)) else out


def angle_jet(rows_of, plain=(), inputs=(), name="jet", kind=ca.MX) -> ca.Function:
    """(a, *inputs) -> [r_0, dr_0/da, r_1, dr_1/da, ..., *plain]: the first-order
    jet in the angle a of the expressions ``rows_of(a)`` returns (numbers or
    CasADi ``kind``, MX or SX, in a and ``inputs``), then the ``plain`` values as they are."""
    a = kind.sym("a")
    rows = []
    for r in rows_of(a):
        r = r if isinstance(r, kind) else kind(r)
        rows += [r, ca.jacobian(r, a)]
    rows += [p if isinstance(p, kind) else kind(p) for p in plain]
    return ca.Function(name, [a, *inputs], [ca.vertcat(*rows)])


def stationary_extremes(opti, name, fn, a_max, a_min, *args):
    """Hold the unknown angles ``a_max``, ``a_min`` at a maximum and a minimum of
    g: ``fn(a, *args)`` returns (g, dg/da, d2g/da2). Four named constraints on
    ``opti`` (anything with Opti's ``constrain``): ``{name}_max`` and
    ``{name}_min`` (dg/da = 0) and ``{name}_max_is_max``, ``{name}_min_is_min``
    (the curvature's sign). Returns (g at a_max, g at a_min)."""
    hi, lo = fn(a_max, *args), fn(a_min, *args)
    opti.constrain(f"{name}_max", hi[1], lower=0.0, upper=0.0)
    opti.constrain(f"{name}_min", lo[1], lower=0.0, upper=0.0)
    opti.constrain(f"{name}_max_is_max", hi[2], upper=0.0)
    opti.constrain(f"{name}_min_is_min", lo[2], lower=0.0)
    return hi[0], lo[0]

