"""Opti.constrain: a bound that is an expression of the unknowns is held
(moved into the row, as IPOPT's bounds are numbers)."""

import numpy as np

from optdesign.solvers import Opti


def solve(bounded_side):
    opti = Opti()
    x = opti.variable(init=0.5, scale=1.0)
    y = opti.variable(init=0.0, scale=1.0)
    if bounded_side == "lower":  # x >= y: nearest to (0, 2) on that side is (1, 1)
        opti.constrain("x_above_y", x, lower=y)
    else:  # y <= x: the same half-plane, as an upper bound
        opti.constrain("y_below_x", y, upper=x)
    opti.minimize(x**2 + (y - 2) ** 2)
    sol = opti.run(tol=1e-10)
    return sol, float(sol.value(x)), float(sol.value(y)), opti.named[0]


def test_a_lower_bound_of_the_unknowns_is_held():
    sol, x, y, _ = solve("lower")
    assert sol.success and np.allclose([x, y], [1.0, 1.0], atol=1e-6)


def test_an_upper_bound_of_the_unknowns_is_held():
    sol, x, y, _ = solve("upper")
    assert sol.success and np.allclose([x, y], [1.0, 1.0], atol=1e-6)


def test_the_moved_row_reads_as_the_named_constraint():
    *_, named = solve("upper")
    assert named.name == "y_below_x" and named.lower == 0.0 and named.upper == np.inf
