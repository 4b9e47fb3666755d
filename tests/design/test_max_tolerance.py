import numpy as np
import pytest

from optdesign.design.constraints import evaluate
from optdesign.design.tolerance import linearised, tolerance_at


@pytest.mark.slow  # a multi-start search re-linearised to the centre, tens of seconds
def test_max_tolerance_moves_to_a_feasible_centre_with_more_tolerance(max_tolerance_study):
    """ye2023 under max_tolerance (a test variant: two starts; the session's optimize
    outcome, whose optimum's cam tests/cli/test_pipeline.py checks)."""
    problem, o = max_tolerance_study.problem, max_tolerance_study.outcome
    assert o.result.success and o.result.exit_status == "Solve_Succeeded"
    assert not any(r["violated"] for r in evaluate(problem, o.optimum.design))
    t = o.optimum.tolerance.t_mm
    assert t > 3 * o.baseline.tolerance.t_mm
    # The stroke band (+-1 deg) is what limits it: both of its sides bind.
    assert set(o.optimum.tolerance.binding) == {"stroke_min", "stroke_max"}
    # So the stroke sits mid-band and t = 1 deg / |grad stroke|_1, the
    # gradient by central differences of the exact model. The optimum is
    # taken at 1e-9 mm (precision.py), which moves the stroke off mid-band by
    # up to |g|_1 * 5e-10 mm, about 1e-7 deg: the sides then differ by that.
    from tests.design.test_tolerance_exact import stroke_gradient_fd

    g = stroke_gradient_fd(o.optimum.design)
    assert t == pytest.approx(1.0 / np.abs(g).sum(), rel=4e-7)


def test_reported_tolerance_holds_at_the_box_corners(ye2023, table2):
    """Every corner of the +-t box keeps the linearised margins >= 0, and t
    is the closed form of the box LP at a fixed centre. (The exact margins
    at the corners: test_tolerance_exact.py.)"""
    import itertools

    tol = tolerance_at(ye2023, table2)
    x0, A, b, names = linearised(ye2023, table2)
    for signs in itertools.product((-1, 1), repeat=4):
        corner = x0 + tol.t_mm * np.array(signs)
        assert np.all(A @ corner <= b + 1e-9)
    t_hand = min(
        (bi - ai @ x0) / np.abs(ai).sum() for ai, bi in zip(A, b)
    )
    assert tol.t_mm == pytest.approx(t_hand, rel=1e-6)
