"""A failed solve names the named constraints that broke, and by how much."""

import numpy as np
import pytest

from optdesign.errors import SolveFailed
from optdesign.solvers import Opti


def test_opti_reports_the_broken_constraint_by_name_and_amount():
    o = Opti()
    x = o.variable(0.5, lower=0.0, upper=1.0)
    o.constrain("needs_two", x, lower=2.0)
    o.constrain("below_five", x, upper=5.0)
    o.minimize(x**2)
    s = o.run()
    assert not s.success
    assert [v.name for v in s.violations] == ["needs_two"]
    np.testing.assert_allclose(s.violations[0].amount, 1.0, rtol=0, atol=1e-6)  # x stops at its bound 1
    assert s.what_broke() == "; worst: needs_two by 1"


def test_a_failed_cam_solve_names_what_broke(ye2023):
    from optdesign.cam.run import cam_spec, run_cam
    from optdesign.pipeline import with_settings
    from optdesign.problem import design_of

    problem = with_settings(ye2023, solver={"max_iter": 10})  # the cam gets 5 x 10 iterations
    spec = cam_spec(problem, design_of(problem), nodes=32)
    spec = type(spec)(**{**spec.__dict__, "harmonics": 2, "stroke": np.radians(300)})  # out of reach
    with pytest.raises(SolveFailed, match=r"did not converge \(IPOPT \w+\); worst: \w+ by [0-9.e+-]+"):
        run_cam(problem, design_of(problem), spec)


def test_a_failed_design_solve_names_what_broke(ye2023):
    from optdesign.design.candidates import nlp_string_length, starts
    from optdesign.design.nlp import build
    from optdesign.design.search import solve_from
    from optdesign.pipeline import with_settings

    problem = with_settings(ye2023, stroke={"target_deg": 300.0})  # beyond the bounds' reach
    nlp = build(problem, "min_mismatch", nlp_string_length(problem))
    sol, _ = solve_from(problem, nlp, starts(problem)[0])
    assert not sol.success
    names = {c.name for c in nlp.opti.named}
    assert sol.violations and {v.name for v in sol.violations} <= names
    assert all(v.amount > 0 for v in sol.violations)


def test_numerical_failures_have_their_own_type_and_exit_3():
    from optdesign.cam.simulate import solve_taut
    from optdesign.errors import NumericalError
    from optdesign.geometry.support import FourierSupport

    alpha = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    with pytest.raises(NumericalError, match="does not close"):  # one Newton step from far off
        solve_taut(FourierSupport.circle(1.2, 2), alpha, "left", 1.7, 1.9, 10.15, 34.7,
                   x0=np.full((3, 16), 3.0), iters=1, tol=0.0)
    assert NumericalError.exit_code == 3 and issubclass(NumericalError, ValueError)
