"""The judge's Newton runs on the numpy closure (cam.simulate._closure_and_jacobian):
its answer must close the closure as cam.closure states it (the one definition,
evaluated on numbers), on both sides, for a profile far from a circle."""

import numpy as np
import pytest

from optdesign.cam.closure import moment_arm, residuals
from optdesign.cam.simulate import arms, solve_taut
from optdesign.geometry.support import FourierSupport


@pytest.mark.parametrize("side", ["left", "right"])
def test_the_judges_state_closes_cam_closure_and_its_arm_is_the_moment_arm(table2, side):
    a, b = np.zeros(7), np.zeros(7)
    a[0], a[2], a[5], b[3], b[6] = 1.2, 0.05, -0.004, 0.02, 0.003
    prof = FourierSupport(a, b)
    alpha = np.linspace(0, 2 * np.pi, 360, endpoint=False)
    g = (table2.r0, table2.r3, table2.d, table2.L)
    x = solve_taut(prof, alpha, side, *g)
    F = residuals(x, alpha, side, prof, *g)
    assert max(np.max(np.abs(f)) for f in F) < 1e-11  # a wrong Jacobian stops Newton far above this
    np.testing.assert_allclose(arms(prof, x, side, alpha, *g), moment_arm(x, prof), rtol=0, atol=1e-13)
