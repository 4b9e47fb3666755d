"""CasADi Functions of the closure model, for derivatives and the NLPs.

``p`` is always the column [r0, r1, r3, d, L] (see design.PARAMS).
"""

from functools import cache

import casadi as ca
import numpy as np

from ..geometry import backend as B
from .closure import drive_loop
from .dimensions import PARAMS


def unpack(p) -> dict:
    return {name: p[i] for i, name in enumerate(PARAMS)}


def _with_derivatives(name, expr_of, inputs=("alpha", "p")) -> ca.Function:
    """Function (alpha, p) -> (f, df/dalpha, d2f/dalpha2)."""
    a = ca.SX.sym("alpha")
    p = ca.SX.sym("p", len(PARAMS))
    f = expr_of(a, unpack(p))
    df = ca.jacobian(f, a)
    return ca.Function(name, [a, p], [f, df, ca.jacobian(df, a)], list(inputs), ["f", "df", "d2f"])


@cache
def theta_function(side: str = "left") -> ca.Function:
    """(alpha, p) -> (theta, dtheta/dalpha, d2theta/dalpha2) of one roller."""
    return _with_derivatives(f"theta_{side}", lambda a, q: drive_loop(a, side, **q).theta)


@cache
def pair_sum_function() -> ca.Function:
    """(alpha, p) -> S = theta_L(alpha) + theta_L(alpha - pi), with derivatives.

    Both strings are taut at once exactly when S is constant; its spread is
    the mismatch of the two rollers (model notes, section 3)."""
    return _with_derivatives(
        "pair_sum",
        lambda a, q: drive_loop(a, "left", **q).theta + drive_loop(a - B.pi, "left", **q).theta,
    )


@cache
def pair_sum_parts_function() -> ca.Function:
    """(alpha, pL, pR) -> S = theta_L(alpha; pL) + theta_L(alpha - pi; pR), with
    alpha-derivatives: each roller from its own part's dimensions (model notes,
    section 8: theta_R(alpha; pR) = theta_L(alpha - pi; pR) up to a constant).
    With different parts S keeps its first harmonic: it is 2 pi-periodic only."""
    a = ca.SX.sym("alpha")
    pl, pr = ca.SX.sym("pL", len(PARAMS)), ca.SX.sym("pR", len(PARAMS))
    f = drive_loop(a, "left", **unpack(pl)).theta + drive_loop(a - B.pi, "left", **unpack(pr)).theta
    df = ca.jacobian(f, a)
    return ca.Function("pair_sum_parts", [a, pl, pr], [f, df, ca.jacobian(df, a)],
                       ["alpha", "pL", "pR"], ["f", "df", "d2f"])


@cache
def peak_parts_gradient_function() -> ca.Function:
    """(pL, pR, a_hi, a_lo) -> (peak, d peak/d[pL; pR]) [mm per mm]: peak = the mean
    lever arm (r1L + r1R)/2 times S(a_hi) - S(a_lo), at fixed extremes (envelope
    theorem), so the gradient is the total one for every part's error."""
    pl, pr = ca.SX.sym("pL", len(PARAMS)), ca.SX.sym("pR", len(PARAMS))
    a_hi, a_lo = ca.SX.sym("a_hi"), ca.SX.sym("a_lo")
    S = pair_sum_parts_function()
    peak = 0.5 * (pl[1] + pr[1]) * (S(a_hi, pl, pr)[0] - S(a_lo, pl, pr)[0])
    q = ca.vertcat(pl, pr)
    return ca.Function("peak_parts_gradient", [pl, pr, a_hi, a_lo], [peak, ca.gradient(peak, q)])


def string_needed(r0, r1, r3, d):
    """Shortest drive string that reaches the bearing at every crank angle [mm].

    The needed length grows with the roller-bearing distance alone, so it is
    largest with the bearing farthest away, at crank angle 0 (left roller)."""
    loop = drive_loop(0.0, "left", r0, r1, r3, d, 0.0)
    return -loop.spare


def turning_guesses(side, r1, d):
    """Crank angles of the turning points (max, min of theta) for a point
    bearing, where they are exact: the pin crosses the roller's tangent
    through the gear centre. A bearing radius moves them a little."""
    lag = ca.asin(r1 / d) if isinstance(r1, (ca.SX, ca.MX)) else np.arcsin(r1 / d)
    shift = 0.0 if side == "left" else np.pi
    return np.pi - lag + shift, -lag + shift


@cache
def stroke_function(side: str = "left") -> ca.Function:
    """p -> (stroke [rad], alpha_max, alpha_min), differentiable in p.

    The turning points solve dtheta/dalpha = 0 by Newton (a CasADi
    rootfinder), so derivatives follow from the implicit function theorem.
    """
    th = theta_function(side)
    a = ca.MX.sym("alpha")
    p = ca.MX.sym("p", len(PARAMS))
    rf = ca.rootfinder(
        f"turning_{side}",
        "newton",
        {"x": a, "p": p, "g": th(a, p)[1]},
        {"abstol": 1e-13, "max_iter": 50, "error_on_fail": True},
    )
    guess_max, guess_min = turning_guesses(side, p[1], p[3])
    a_max = rf(guess_max, p)
    a_min = rf(guess_min, p)
    stroke = th(a_max, p)[0] - th(a_min, p)[0]
    return ca.Function(
        f"stroke_{side}", [p], [stroke, a_max, a_min], ["p"], ["stroke", "alpha_max", "alpha_min"]
    )


@cache
def peak_gradient_function() -> ca.Function:
    """(p, a_hi, a_lo) -> d(peak stuck/slack)/dp [mm per unit of p].

    peak = r1 (S(a_hi) - S(a_lo)) at the extremes of S; moving the extremes
    changes it only to second order (envelope theorem), so the gradient at
    fixed a_hi, a_lo is the total one."""
    p = ca.SX.sym("p", len(PARAMS))
    a_hi, a_lo = ca.SX.sym("a_hi"), ca.SX.sym("a_lo")
    S = pair_sum_function()
    peak = p[1] * (S(a_hi, p)[0] - S(a_lo, p)[0])
    return ca.Function("peak_gradient", [p, a_hi, a_lo], [ca.gradient(peak, p)])
