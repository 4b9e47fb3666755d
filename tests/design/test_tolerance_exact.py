"""The reported manufacturing tolerance against the exact model, not the LP's
own linearisation: every corner of the +-t box simulated, and t from a
finite-difference gradient of the stroke."""

import itertools

import numpy as np
import pytest

from optdesign.design.constraints import evaluate
from optdesign.design.tolerance import tolerance_at
from optdesign.model import Design, simulate
from optdesign.problem.schema import VARIABLES

# The worst exact margin at the corners of the reported box is +4.2e-4 deg
# today (stroke_min, Table 2): the linearisation's second-order error. A
# corner may fall short by 3x that, no more.
LINEARISATION_DEG = 1.3e-3


def corner_margins(problem, design, t):
    """Smallest exact margin of each constraint over the 16 corners of +-t."""
    x0 = np.array([getattr(design, n) for n in VARIABLES])
    worst = {}
    for signs in itertools.product((-1, 1), repeat=len(VARIABLES)):
        corner = Design(*(x0 + t * np.array(signs)), design.L)
        for row in evaluate(problem, corner):
            worst[row["name"]] = min(worst.get(row["name"], np.inf), row["margin"])
    return worst


def stroke_gradient_fd(design, h=1e-6):
    """d stroke / d (r0, r1, r3, d) [deg/mm], central differences on simulate."""
    g = []
    for n in VARIABLES:
        up = simulate(design.with_(**{n: getattr(design, n) + h}), 720).stroke_left
        dn = simulate(design.with_(**{n: getattr(design, n) - h}), 720).stroke_left
        g.append(np.degrees(up - dn) / (2 * h))
    return np.array(g)


def test_no_corner_of_the_box_breaks_an_exact_constraint(ye2023, table2):
    tol = tolerance_at(ye2023, table2)
    assert tol.binding == ["stroke_min"]
    worst = corner_margins(ye2023, table2, tol.t_mm)
    assert min(worst.values()) >= -LINEARISATION_DEG, worst
    # 5 % more and the binding constraint breaks at some corner, by far more
    # than the linearisation error: 0.05 t |grad|_1 = 0.017 deg.
    over = corner_margins(ye2023, table2, 1.05 * tol.t_mm)
    assert over["stroke_min"] < -10 * LINEARISATION_DEG
    assert all(m > 0 for name, m in over.items() if name != "stroke_min")


def test_tolerance_is_the_stroke_margin_over_the_l1_norm_of_its_gradient(ye2023, table2):
    """Where only the stroke band binds, t = margin / |grad stroke|_1: the
    box's worst corner moves the stroke by t |grad|_1. The gradient is taken
    by central differences of the exact model, not by CasADi; the two agree
    to 2.8e-8 (relative) today."""
    tol = tolerance_at(ye2023, table2)
    margin = np.degrees(simulate(table2, 720).stroke_left) - (ye2023.stroke.target_deg - ye2023.stroke.tolerance_deg)
    t_fd = margin / np.abs(stroke_gradient_fd(table2)).sum()
    assert tol.t_mm == pytest.approx(t_fd, rel=1e-7)
